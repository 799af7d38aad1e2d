#include "runtime/scenario.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "runtime/csv_log.hpp"
#include "runtime/loop.hpp"

namespace stride::runtime {

Scenario scenario_from_config(config::Config config) {
  Scenario s{std::move(config)};
  const auto run = s.config.section("scenario");
  s.name = run.string("name");
  s.description = run.has("description") ? run.string("description") : "";
  s.duration_s = run.number("duration_s", 0.01, 36000.0);
  s.seed = static_cast<std::uint64_t>(run.integer("seed", 0, 2147483647));
  s.robot = model::parse_robot_description(s.config.section("robot"));
  s.controller = control::parse_walking_params(s.config.section("controller"));
  s.sim = sim::parse_sim_params(s.config.section("sim"), 1.0 / s.controller.rate_hz);
  s.config.check_all_used();
  return s;
}

Scenario load_scenario(const std::filesystem::path& path,
                       const std::vector<std::pair<std::string, std::string>>& sets) {
  config::Config cfg = config::Config::load_file(path);
  for (const auto& [key, value] : sets) cfg.set(key, value);
  return scenario_from_config(std::move(cfg));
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
  j["peak_torque_Nm"] = num(s.peak_torque_Nm);
  j["voltage_saturation_fraction"] = num(s.voltage_saturation_fraction);
  j["wall_time_s"] = num(s.wall_time_s);
  j["real_time_factor"] = num(s.real_time_factor);
  return j.dump(2) + "\n";
}

RunOutput run_simulation(const Scenario& scenario, const std::filesystem::path& out_dir) {
  sim::MujocoBackend backend(scenario.robot, scenario.sim, scenario.seed);
  control::WalkingController controller(scenario.robot, scenario.controller);
  MetricsAccumulator metrics(scenario.robot.total_mass_kg(), scenario.robot.motor.voltage_limit_V,
                             1.0 / scenario.controller.rate_hz);
  std::unique_ptr<CsvLog> log;
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    std::ofstream(out_dir / "config.yaml") << scenario.config.to_yaml();
    log = std::make_unique<CsvLog>((out_dir / "cycles.csv").string());
  }
  LoopOptions opt;
  opt.duration_s = scenario.duration_s;
  const auto t0 = std::chrono::steady_clock::now();
  const LoopResult r = run_lockstep(backend, controller, opt, metrics, log.get());
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RunOutput out;
  out.cycles = r.cycles;
  out.summary = metrics.finish(r.sim_time_s, wall);
  if (!out_dir.empty()) {
    log.reset();
    std::ofstream(out_dir / "summary.json") << summary_json(scenario, out.summary);
  }
  return out;
}

}  // namespace stride::runtime
