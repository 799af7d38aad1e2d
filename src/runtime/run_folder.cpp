#include "runtime/run_folder.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

namespace stride::runtime {
namespace fs = std::filesystem;

namespace {

void write_text(const fs::path& path, const std::string& content) {
  std::ofstream f(path);
  f << content;
  f.close();
  if (!f) throw std::runtime_error(path.string() + ": cannot write");
}

}  // namespace

RunFolder::RunFolder(const fs::path& dir, const Scenario& scenario, const RunFolderOptions& options)
    : dir_(dir), scenario_(scenario) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec)
    throw std::runtime_error(dir_.string() + ": cannot create the run folder: " + ec.message());
  write_text(dir_ / "config.yaml", scenario.config.to_yaml());
  if (options.cycle_logs) {
    csv_ = std::make_unique<CsvLog>((dir_ / "cycles.csv").string());
    mcap_ = std::make_unique<log::McapLog>((dir_ / "log.mcap").string(), scenario.mcap);
    async_ = std::make_unique<AsyncSink>(
        std::vector<CycleSink*>{csv_.get(), mcap_.get()},
        AsyncSinkOptions{options.ring_capacity, options.drop_when_full});
  }
}

void RunFolder::write_file(const std::string& name, const std::string& content) const {
  write_text(dir_ / name, content);
}

void RunFolder::finish(const Summary& summary) const {
  write_text(dir_ / "report.md", summary_markdown(scenario_, summary));
  write_text(dir_ / "summary.json", summary_json(scenario_, summary));
}

std::string summary_json(const Scenario& scenario, const Summary& s) {
  auto num = [](double v) -> nlohmann::json {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["seed"] = scenario.seed;
  j["fell"] = s.fell;
  j["final_state"] = std::string(name(static_cast<WalkState>(s.final_state)));
  j["fault_flags"] = s.fault_flags;
  j["duration_s"] = s.duration_s;
  j["steps"] = s.steps;
  j["velocity_desired_mps"] = s.velocity_desired_mps;
  j["mean_velocity_mps"] = num(s.mean_velocity_mps);
  j["velocity_error_mps"] = num(s.velocity_error_mps);
  j["step_length_mean_m"] = num(s.step_length_mean_m);
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [output, rms] : s.output_rms) out[output] = num(rms);
  j["output_rms"] = out;
  j["ik_error_rms"] = num(s.ik_error_rms);
  j["ik_failures"] = s.ik_failures >= 0 ? nlohmann::json(s.ik_failures) : nlohmann::json(nullptr);
  j["joint_error_rms_rad"] = num(s.joint_error_rms_rad);
  j["energy_J"] = num(s.energy_J);
  j["distance_m"] = num(s.distance_m);
  j["cot"] = num(s.cot);
  j["cot_mechanical"] = num(s.cot_mechanical);
  j["power_mean_W"] = num(s.power_mean_W);
  j["com_velocity_mean_mps"] = num(s.com_velocity_mean_mps);
  j["com_velocity_std_mps"] = num(s.com_velocity_std_mps);
  j["stance_slip_rms_mps"] = num(s.stance_slip_rms_mps);
  if (s.has_push) {
    nlohmann::json p;
    p["start_s"] = s.push_start_s;
    p["velocity_error_before_mps"] = num(s.push_velocity_error_before_mps);
    p["velocity_error_after_mps"] = num(s.push_velocity_error_after_mps);
    p["step_length_mean_after_m"] = num(s.push_step_length_mean_after_m);
    j["push"] = p;
  }
  j["peak_torque_Nm"] = num(s.peak_torque_Nm);
  j["voltage_saturation_fraction"] = num(s.voltage_saturation_fraction);
  j["wall_time_s"] = num(s.wall_time_s);
  j["real_time_factor"] = num(s.real_time_factor);
  j["log_records_dropped"] =
      s.log_records_dropped >= 0 ? nlohmann::json(s.log_records_dropped) : nlohmann::json(nullptr);
  return j.dump(2) + "\n";
}

std::string summary_markdown(const Scenario& scenario, const Summary& s) {
  const auto rms = [&](std::string_view output) {
    for (const auto& [o, v] : s.output_rms) {
      if (o == output) return v;
    }
    return std::nan("");
  };
  char buf[4096];
  std::snprintf(
      buf, sizeof(buf),
      "# %s\n\n%s\n\n"
      "| metric | value |\n|---|---|\n"
      "| result | %s (final state: %s) |\n"
      "| simulated time | %.2f s |\n"
      "| steps | %d |\n"
      "| desired speed | %.3f m/s |\n"
      "| mean speed, last half | %.4f m/s (error %.4f m/s) |\n"
      "| mean step length, last half | %.4f m |\n"
      "| output RMS com_z / swing_x / swing_z / pitch | %.4f m / %.4f m / %.4f m / %.4f rad |\n"
      "| IK residual RMS | %.2e (failures: %d) |\n"
      "| joint tracking RMS | %.4f rad |\n"
      "| electrical energy | %.1f J over %.2f m (COT %.2f) |\n"
      "| peak motor torque | %.2f N m (voltage at the 12 V limit in %.1f %% of cycles) |\n"
      "| wall time | %.2f s (%.1fx real time) |\n\n"
      "Files: `summary.json` (these numbers), `config.yaml` (the resolved configuration: "
      "`stride sim config.yaml` reruns it), `cycles.csv` (one row per control cycle), `log.mcap` "
      "(every topic, ROS 2 CDR: `stride log info log.mcap`).\n",
      scenario.name.c_str(), scenario.description.c_str(), s.fell ? "FELL" : "walked",
      std::string(name(static_cast<WalkState>(s.final_state))).c_str(), s.duration_s, s.steps,
      s.velocity_desired_mps, s.mean_velocity_mps, s.velocity_error_mps, s.step_length_mean_m,
      rms("com_z"), rms("swing_x"), rms("swing_z"), rms("pitch"), s.ik_error_rms, s.ik_failures,
      s.joint_error_rms_rad, s.energy_J, s.distance_m, s.cot, s.peak_torque_Nm,
      100.0 * s.voltage_saturation_fraction, s.wall_time_s, s.real_time_factor);
  return buf;
}

MetricsSetup metrics_setup(const Scenario& s) {
  return {s.robot.total_mass_kg(), s.robot.motor.voltage_limit_V, 1.0 / s.control_rate_hz,
          s.gravity_mps2};
}

RunOutput run(const Scenario& scenario, Backend& backend, Controller& controller,
              const RunOptions& options) {
  MetricsAccumulator metrics(metrics_setup(scenario));
  std::vector<CycleSink*> sinks = {&metrics};
  if (options.folder != nullptr && options.folder->sink() != nullptr) {
    sinks.push_back(options.folder->sink());
  }
  sinks.insert(sinks.end(), options.sinks.begin(), options.sinks.end());
  LoopOptions loop;
  loop.duration_s = scenario.duration_s;
  loop.stop_at_s = scenario.stop_at_s;
  loop.control_period_s = 1.0 / scenario.control_rate_hz;
  loop.pacer = options.pacer;
  loop.stop_sources = options.stop_sources;
  const auto t0 = std::chrono::steady_clock::now();
  RunOutput out;
  out.loop = run_lockstep(backend, controller, loop, sinks);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.summary =
      metrics.finish(static_cast<double>(out.loop.cycles) / scenario.control_rate_hz, wall);
  if (options.folder != nullptr)
    out.summary.log_records_dropped = options.folder->dropped_records();
  return out;
}

}  // namespace stride::runtime
