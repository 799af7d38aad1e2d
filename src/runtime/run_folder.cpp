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

namespace {

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

/// `key` as measured; an estimate under `key_estimated` (and null under `key`, so no reader
/// takes an estimate for a measurement); null when nothing could give it.
void put(nlohmann::json& j, const std::string& key, double v, Provenance from) {
  j[key] = from == Provenance::kMeasured ? number_or_null(v) : nlohmann::json(nullptr);
  if (from == Provenance::kEstimated) j[key + "_estimated"] = number_or_null(v);
}

}  // namespace

std::string summary_json(const Scenario& scenario, const Summary& s) {
  const auto num = number_or_null;
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["seed"] = scenario.seed;
  j["outcome"] = std::string(name(s.outcome));
  j["outcome_reason"] = s.outcome_reason;
  j["fell"] = s.fell;
  j["final_state"] = std::string(name(static_cast<WalkState>(s.final_state)));
  j["fault_flags"] = s.fault_flags;
  j["duration_s"] = s.duration_s;
  j["steps"] = s.steps;
  // One window per family of metrics (docs/metrics.md lists the keys of each).
  constexpr const char* kLastHalf = "last half of the run";
  nlohmann::json windows;
  windows["last_half_s"] = {num(s.last_half_start_s), num(s.last_half_end_s)};
  windows["speed"] = kLastHalf;
  windows["energy"] = kLastHalf;
  windows["com_velocity"] = kLastHalf;
  windows["slip"] = "walking cycles in the last half of the run";
  windows["tracking"] = "walking cycles of the whole run";
  windows["actuation"] = "the whole run";
  if (s.has_push) {
    windows["push_before"] = "steps landing in the 3 s before push.start_s";
    windows["push_after"] = "steps landing in the last 5 s of the run";
  }
  if (s.has_faults) {
    windows["fault_recovery"] =
        "10 s from the end of the first fault (from its start if it lasts to the end of the run), "
        "or to the end of the run if at least 2 s";
  }
  j["windows"] = windows;
  j["velocity_desired_mps"] = s.velocity_desired_mps;
  j["mean_velocity_mps"] = num(s.mean_velocity_mps);
  j["velocity_error_mps"] = num(s.velocity_error_mps);
  j["step_velocity_error_mps"] = num(s.step_velocity_error_mps);
  j["step_length_mean_m"] = num(s.step_length_mean_m);
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [output, rms] : s.output_rms) out[output] = num(rms);
  j["output_rms"] = out;
  j["ik_error_rms"] = num(s.ik_error_rms);
  j["ik_failures"] = s.ik_failures >= 0 ? nlohmann::json(s.ik_failures) : nlohmann::json(nullptr);
  j["joint_error_rms_rad"] = num(s.joint_error_rms_rad);
  put(j, "energy_window_J", s.energy_window_J, s.electrical);
  j["distance_window_m"] = num(s.distance_window_m);
  put(j, "power_mean_W", s.power_mean_W, s.electrical);
  put(j, "cot", s.cot, s.electrical);
  put(j, "cot_mechanical", s.cot_mechanical, s.mechanical);
  j["com_velocity_mean_mps"] = num(s.com_velocity_mean_mps);
  j["com_velocity_std_mps"] = num(s.com_velocity_std_mps);
  j["stance_slip_rms_mps"] = num(s.stance_slip_rms_mps);
  if (s.has_push) {
    nlohmann::json p;
    p["start_s"] = s.push_start_s;
    p["step_velocity_error_before_mps"] = num(s.push_step_velocity_error_before_mps);
    p["step_velocity_error_after_mps"] = num(s.push_step_velocity_error_after_mps);
    p["step_length_mean_after_m"] = num(s.push_step_length_mean_after_m);
    j["push"] = p;
  }
  if (s.has_faults) {
    const FaultTrial& f = s.faults;
    const auto text = [](const std::string& t) {
      return t.empty() ? nlohmann::json(nullptr) : nlohmann::json(t);
    };
    nlohmann::json fj;
    fj["scheduled"] = f.scheduled;
    fj["injected"] = f.injected;
    fj["type"] = text(f.type);
    fj["start_s"] = num(f.start_s);
    fj["end_s"] = num(f.end_s);  // null: it lasts to the end of the run
    fj["detectable_s"] = num(f.detectable_s);
    fj["detected_s"] = num(f.detected_s);
    fj["detected_by"] = text(f.detected_by);
    fj["detected_reason"] = text(f.reason);
    fj["safe_state_s"] = num(f.safe_state_s);
    fj["safe_state_latency_s"] = num(f.safe_state_latency_s);
    fj["recovery_window_s"] =
        std::isfinite(f.recovery_window_start_s)
            ? nlohmann::json{num(f.recovery_window_start_s), num(f.recovery_window_end_s)}
            : nlohmann::json(nullptr);
    fj["recovery_speed_error_mps"] = num(f.recovery_speed_error_mps);
    fj["handled"] = text(std::string(name(f.handled)));
    fj["handled_reason"] = f.handled_reason;
    j["faults"] = fj;
  }
  put(j, "peak_torque_Nm", s.peak_torque_Nm, s.mechanical);
  j["voltage_saturation_fraction"] = num(s.voltage_saturation_fraction);
  j["wall_time_s"] = num(s.wall_time_s);
  j["real_time_factor"] = num(s.real_time_factor);
  j["log_records_dropped"] =
      s.log_records_dropped >= 0 ? nlohmann::json(s.log_records_dropped) : nlohmann::json(nullptr);
  return j.dump(2) + "\n";
}

std::string summary_markdown(const Scenario& scenario, const Summary& s) {
  // A value, "n/a" when not measured, "(estimated)" after an estimate.
  const auto value = [](double v, const char* format, Provenance from = Provenance::kMeasured) {
    if (!std::isfinite(v) || from == Provenance::kAbsent) return std::string("n/a");
    char b[64];
    std::snprintf(b, sizeof b, format, v);
    return std::string(b) + (from == Provenance::kEstimated ? " (estimated)" : "");
  };
  std::string outputs_names, outputs_values;
  for (const auto& [output, rms] : s.output_rms) {
    outputs_names += (outputs_names.empty() ? "" : " / ") + output;
    outputs_values += (outputs_values.empty() ? "" : " / ") + value(rms, "%.4f");
  }
  std::string md = "# " + scenario.name + "\n\n" + scenario.description + "\n\n";
  md += "| metric | value |\n|---|---|\n";
  const auto row = [&md](const std::string& metric, const std::string& v) {
    md += "| " + metric + " | " + v + " |\n";
  };
  row("outcome", std::string(name(s.outcome)) + ": " + s.outcome_reason);
  row("final state", std::string(name(static_cast<WalkState>(s.final_state))));
  row("run time", value(s.duration_s, "%.2f s"));
  row("steps", std::to_string(s.steps));
  row("desired speed", value(s.velocity_desired_mps, "%.3f m/s"));
  row("mean speed, last half", value(s.mean_velocity_mps, "%.4f m/s") + " (error of the mean " +
                                   value(s.velocity_error_mps, "%.4f m/s") + ", per step " +
                                   value(s.step_velocity_error_mps, "%.4f m/s") + ")");
  row("mean step length, last half", value(s.step_length_mean_m, "%.4f m"));
  if (!s.output_rms.empty()) {
    row("output RMS while walking, " + outputs_names, outputs_values + " (m, rad)");
  }
  row("IK residual RMS",
      value(s.ik_error_rms, "%.2e") + " (failures: " + std::to_string(s.ik_failures) + ")");
  row("joint tracking RMS", value(s.joint_error_rms_rad, "%.4f rad"));
  row("electrical energy, last half", value(s.energy_window_J, "%.1f J", s.electrical) + " over " +
                                          value(s.distance_window_m, "%.2f m") + " (COT " +
                                          value(s.cot, "%.2f", s.electrical) + ", mean power " +
                                          value(s.power_mean_W, "%.2f W", s.electrical) + ")");
  row("peak motor torque",
      value(s.peak_torque_Nm, "%.2f N m", s.mechanical) + " (voltage at the limit in " +
          value(100.0 * s.voltage_saturation_fraction, "%.1f %%") + " of cycles)");
  if (s.has_faults) {
    const FaultTrial& f = s.faults;
    const std::string handled =
        f.handled == FaultHandling::kNotJudged ? "not judged" : std::string(name(f.handled));
    row("first injected fault",
        (f.type.empty() ? "none" : f.type) + " at " + value(f.start_s, "%.3f s") + ": " + handled +
            " (" + f.handled_reason + "); detectable " + value(f.detectable_s, "%.4f s") +
            ", detected " + value(f.detected_s, "%.4f s") +
            (f.detected_by.empty() ? "" : " by the " + f.detected_by) + ", safe state " +
            value(f.safe_state_s, "%.4f s"));
  }
  row("wall time",
      value(s.wall_time_s, "%.2f s") + " (" + value(s.real_time_factor, "%.1fx") + " real time)");
  md +=
      "\nFiles: `summary.json` (these numbers; docs/metrics.md defines them), `config.yaml` (the "
      "resolved configuration: `stride sim config.yaml` reruns it), `cycles.csv` (one row per "
      "control cycle), `log.mcap` (every topic, ROS 2 CDR: `stride log info log.mcap`).\n";
  return md;
}

MetricsSetup metrics_setup(const Scenario& s) {
  return {s.robot.total_mass_kg(), s.robot.motor.voltage_limit_V, 1.0 / s.control_rate_hz,
          s.gravity_mps2, s.robot.motor};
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
  out.summary = metrics.finish(static_cast<double>(out.loop.cycles) / scenario.control_rate_hz,
                               wall, out.loop, backend.fault_report());
  if (options.folder != nullptr)
    out.summary.log_records_dropped = options.folder->dropped_records();
  return out;
}

}  // namespace stride::runtime
