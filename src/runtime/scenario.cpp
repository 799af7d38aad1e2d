#include "runtime/scenario.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "log/mcap_log.hpp"
#include "runtime/csv_log.hpp"
#include "runtime/loop.hpp"

namespace stride::runtime {

Scenario scenario_from_config(config::Config config) {
  Scenario s;
  s.config = std::move(config);
  const auto run = s.config.section("scenario");
  s.name = run.string("name");
  s.description = run.has("description") ? run.string("description") : "";
  s.duration_s = run.number("duration_s", 0.01, 36000.0);
  s.seed = static_cast<std::uint64_t>(run.integer("seed", 0, 2147483647));
  s.stop_at_s = run.number_or("stop_at_s", -1.0, -1.0, 36000.0);
  s.robot = model::parse_robot_description(s.config.section("robot"));
  const auto controller = s.config.section("controller");
  if (controller.has("type")) s.controller_type = controller.choice("type", {"hlip", "raibert"});
  if (s.controller_type == "raibert") {
    s.raibert = examples::parse_raibert_params(controller);
    s.controller.rate_hz = s.raibert.rate_hz;
  } else {
    s.controller = control::parse_walking_params(controller);
  }
  s.sim = sim::parse_sim_params(s.config.section("sim"), 1.0 / s.controller.rate_hz);
  if (s.config.has("log.mcap")) {
    const auto mcap = s.config.section("log.mcap");
    s.mcap.chunk_bytes = static_cast<std::size_t>(mcap.integer("chunk_bytes", 4096, 1 << 28));
    s.mcap.chunk_max_s = mcap.number("chunk_max_s", 0.001, 3600.0);
    s.mcap.compression = mcap.choice("compression", {"zstd", "none"}) == "zstd"
                             ? stride::log::McapCompression::kZstd
                             : stride::log::McapCompression::kNone;
    s.mcap.zstd_level = mcap.integer("zstd_level", -7, 19);
  }
  s.config.check_all_used();
  return s;
}

std::filesystem::path resolve_scenario(const std::string& arg) {
  namespace fs = std::filesystem;
  if (fs::exists(arg)) return arg;
  const bool looks_like_path = arg.find('/') != std::string::npos || arg.ends_with(".yaml");
  std::vector<fs::path> dirs;
  for (const fs::path& d : config::config_dirs()) dirs.push_back(d / "scenarios");
  if (!looks_like_path) {
    for (const auto& d : dirs) {
      if (fs::exists(d / (arg + ".yaml"))) return d / (arg + ".yaml");
    }
  }
  std::string known;
  for (const auto& d : dirs) {
    if (!fs::is_directory(d)) continue;
    for (const auto& e : fs::directory_iterator(d)) {
      if (e.path().extension() == ".yaml")
        known += (known.empty() ? "" : ", ") + e.path().stem().string();
    }
    if (!known.empty()) break;
  }
  throw config::ConfigError(arg + ": no such scenario file or name (known scenarios: " + known +
                            ")");
}

Scenario load_scenario(const std::filesystem::path& path, const std::vector<Override>& overrides) {
  config::Config cfg = config::Config::load_file(path);
  for (const auto& o : overrides) cfg.set(o.key, o.value, o.source);
  return scenario_from_config(std::move(cfg));
}

Scenario load_scenario(const std::filesystem::path& path,
                       const std::vector<std::pair<std::string, std::string>>& sets) {
  std::vector<Override> overrides;
  for (const auto& [key, value] : sets) overrides.push_back({key, value});
  return load_scenario(path, overrides);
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
  nlohmann::json out;
  for (int i = 0; i < kNumOutputs; ++i) out[std::string(kOutputNames[i])] = num(s.output_rms[i]);
  j["output_rms"] = out;
  j["ik_error_rms"] = num(s.ik_error_rms);
  j["ik_failures"] = s.ik_failures;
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
  return j.dump(2) + "\n";
}

std::string summary_markdown(const Scenario& scenario, const Summary& s) {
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
      s.output_rms[kComZ], s.output_rms[kSwingX], s.output_rms[kSwingZ], s.output_rms[kPitch],
      s.ik_error_rms, s.ik_failures, s.joint_error_rms_rad, s.energy_J, s.distance_m, s.cot,
      s.peak_torque_Nm, 100.0 * s.voltage_saturation_fraction, s.wall_time_s, s.real_time_factor);
  return buf;
}

std::unique_ptr<Controller> make_controller(const Scenario& scenario) {
  if (scenario.controller_type == "raibert") {
    return std::make_unique<examples::RaibertWalker>(scenario.robot, scenario.raibert);
  }
  return std::make_unique<control::WalkingController>(scenario.robot, scenario.controller);
}

RunOutput run_simulation(const Scenario& scenario, const std::filesystem::path& out_dir,
                         const ExtraLogFactory& extra_log) {
  sim::MujocoBackend backend(scenario.robot, scenario.sim, scenario.seed);
  const std::unique_ptr<Controller> controller_ptr = make_controller(scenario);
  Controller& controller = *controller_ptr;
  MetricsAccumulator metrics(scenario.robot.total_mass_kg(), scenario.robot.motor.voltage_limit_V,
                             1.0 / scenario.controller.rate_hz, scenario.sim.mjcf.gravity_mps2);
  // Before the run folder is touched: a sink that cannot start (no ffmpeg) leaves it as it was.
  CycleLog* extra = extra_log ? extra_log(backend) : nullptr;
  std::unique_ptr<CsvLog> log;
  std::unique_ptr<stride::log::McapLog> mcap;
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    std::ofstream(out_dir / "config.yaml") << scenario.config.to_yaml();
    log = std::make_unique<CsvLog>((out_dir / "cycles.csv").string());
    mcap = std::make_unique<stride::log::McapLog>((out_dir / "log.mcap").string(), scenario.mcap);
  }
  LoopOptions opt;
  opt.duration_s = scenario.duration_s;
  opt.stop_at_s = scenario.stop_at_s;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<CycleLog*> logs;
  if (log) logs.push_back(log.get());
  if (mcap) logs.push_back(mcap.get());
  if (extra != nullptr) logs.push_back(extra);
  const LoopResult r = run_lockstep(backend, controller, opt, metrics, logs);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RunOutput out;
  out.cycles = r.cycles;
  // Cycles x period: the physics clock accumulates rounding in its last digits.
  out.summary = metrics.finish(
      static_cast<double>(r.cycles) / scenario.controller.rate_hz, wall,
      backend.disturbance_rig().active() ? backend.disturbance_rig().first_start_s() : -1.0);
  if (!out_dir.empty()) {
    log.reset();
    mcap->close();  // summary + footer; throws on a write error
    std::ofstream(out_dir / "summary.json") << summary_json(scenario, out.summary);
    std::ofstream(out_dir / "report.md") << summary_markdown(scenario, out.summary);
  }
  return out;
}

}  // namespace stride::runtime
