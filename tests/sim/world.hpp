// Test support: a MujocoBackend's inputs read from a scenario file without the runtime layer.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "config/config.hpp"
#include "model/rig_description.hpp"
#include "model/robot_description.hpp"
#include "sim/mujoco_backend.hpp"

namespace stride::sim {

using Sets = std::vector<std::pair<std::string, std::string>>;

/// What MujocoBackend needs from a scenario file, read without the runtime layer (this is the
/// same parsing the scenario and the sim back-end's factory do for robot, world, rig,
/// controller.rate_hz, sim and seed).
struct World {
  model::RobotDescription robot;
  model::RigDescription rig;
  SimParams sim;
  std::uint64_t seed = 0;
};

inline World LoadWorld(const std::filesystem::path& scenario, const Sets& sets = {}) {
  config::Config c = config::Config::load_file(scenario);
  for (const auto& [k, v] : sets) c.set(k, v);
  // A scenario that names no rig runs with the shipped one, as in scenario_from_config.
  c.add_default_section("rig", config::find_config_file("rig/default.yaml"));
  World w;
  w.robot = model::parse_robot_description(c.section("robot"));
  w.rig = model::parse_rig_description(c.section("rig"));
  const double rate_hz = c.section("controller").number("rate_hz", 50.0, 10000.0);
  w.sim = parse_sim_params(c.section("sim"), w.rig, 1.0 / rate_hz,
                           c.section("world").number("gravity_mps2", 0.1, 100.0));
  w.seed = static_cast<std::uint64_t>(c.section("scenario").integer("seed", 0, 2147483647));
  return w;
}

}  // namespace stride::sim
