#include "bench/bench_log.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <vector>

#include "control/walking_controller.hpp"
#include "log/mcap_log.hpp"
#include "runtime/csv_log.hpp"
#include "runtime/loop.hpp"
#include "sim/mujoco_backend.hpp"

namespace stride::bench {
namespace {

using Clock = std::chrono::steady_clock;

struct Cycle {
  Observation obs;
  JointCommand cmd;
  ControllerState st;
  Diagnostics diag;
  bool has_diag = false;
};

// A sink that keeps every cycle (reserved up front).
class Recorder final : public CycleLog {
 public:
  explicit Recorder(std::size_t n) { cycles.reserve(n); }
  void write(const Observation& obs, const JointCommand& cmd, const ControllerState& st,
             const Diagnostics* diag) override {
    cycles.push_back({obs, cmd, st, diag != nullptr ? *diag : Diagnostics{}, diag != nullptr});
  }
  std::vector<Cycle> cycles;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Seconds to write all cycles through `log`.
double replay(CycleLog& log, const std::vector<Cycle>& cycles) {
  const auto t0 = Clock::now();
  for (const Cycle& c : cycles) log.write(c.obs, c.cmd, c.st, c.has_diag ? &c.diag : nullptr);
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

LogCost measure_log_cost(const runtime::Scenario& s, double seconds, int repetitions) {
  sim::MujocoBackend backend(s.robot, s.sim, s.seed);
  control::WalkingController controller(s.robot, s.controller);
  runtime::MetricsAccumulator metrics(s.robot.total_mass_kg(), s.robot.motor.voltage_limit_V,
                                      1.0 / s.controller.rate_hz, s.sim.mjcf.gravity_mps2);
  Recorder rec(static_cast<std::size_t>(seconds * s.controller.rate_hz) + 16);
  runtime::LoopOptions opt;
  opt.duration_s = seconds;
  CycleLog* sinks[] = {&rec};
  runtime::run_lockstep(backend, controller, opt, metrics, sinks);

  LogCost cost;
  cost.cycles = static_cast<long>(rec.cycles.size());
  if (rec.cycles.empty()) return cost;
  const auto dir =
      std::filesystem::temp_directory_path() / ("stride-bench-log-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto csv_path = (dir / "cycles.csv").string();
  const auto mcap_path = (dir / "log.mcap").string();
  std::vector<double> csv_ns, mcap_ns;
  const auto n = static_cast<double>(rec.cycles.size());
  for (int k = 0; k <= repetitions; ++k) {
    double csv_s = 0.0;
    double mcap_s = 0.0;
    {
      runtime::CsvLog csv(csv_path);
      csv_s = replay(csv, rec.cycles);
    }
    {
      log::McapLog mcap(mcap_path, s.mcap);
      mcap_s = replay(mcap, rec.cycles);
      // close() writes the summary once per file: counted, spread over the cycles.
      const auto t0 = Clock::now();
      mcap.close();
      mcap_s += std::chrono::duration<double>(Clock::now() - t0).count();
    }
    if (k == 0) continue;  // warm-up (page cache, first-chunk buffer growth)
    csv_ns.push_back(csv_s * 1e9 / n);
    mcap_ns.push_back(mcap_s * 1e9 / n);
  }
  cost.csv_ns_per_cycle = median(csv_ns);
  cost.mcap_ns_per_cycle = median(mcap_ns);
  cost.csv_bytes_per_cycle = static_cast<double>(std::filesystem::file_size(csv_path)) / n;
  cost.mcap_bytes_per_cycle = static_cast<double>(std::filesystem::file_size(mcap_path)) / n;
  std::filesystem::remove_all(dir);
  return cost;
}

}  // namespace stride::bench
