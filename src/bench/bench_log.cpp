#include "bench/bench_log.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <vector>

#include "builtin/builtin.hpp"
#include "log/mcap_log.hpp"
#include "runtime/csv_log.hpp"
#include "runtime/loop.hpp"

namespace stride::bench {
namespace {

using Clock = std::chrono::steady_clock;

// A sink that keeps every cycle (reserved up front) and the run's telemetry names.
class Recorder final : public CycleSink {
 public:
  explicit Recorder(std::size_t n) { cycles.reserve(n); }
  void begin(const TelemetryNames& n) override {
    controller.assign(n.controller.begin(), n.controller.end());
    backend.assign(n.backend.begin(), n.backend.end());
  }
  void write(const CycleRecord& record) override { cycles.push_back(record); }
  TelemetryNames names() const { return {controller, backend}; }
  std::vector<CycleRecord> cycles;
  std::vector<std::string_view> controller, backend;  // views of the controller's own names
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Seconds to write all cycles through `log`.
double replay(CycleSink& log, const std::vector<CycleRecord>& cycles) {
  const auto t0 = Clock::now();
  for (const CycleRecord& c : cycles) log.write(c);
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

LogCost measure_log_cost(const runtime::Scenario& s, double seconds, int repetitions) {
  const registry::Registry registry = builtin::make_registry();
  builtin::Built run = builtin::build(registry, s, "sim");
  Recorder rec(static_cast<std::size_t>(seconds * s.control_rate_hz) + 16);
  runtime::LoopOptions opt;
  opt.duration_s = seconds;
  CycleSink* sinks[] = {&rec};
  runtime::run_lockstep(*run.backend, *run.controller, opt, sinks);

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
      csv.begin(rec.names());
      csv_s = replay(csv, rec.cycles);
    }
    {
      log::McapLog mcap(mcap_path, s.mcap);
      mcap.begin(rec.names());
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
