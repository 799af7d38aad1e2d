// Shared helpers of model_test: the default description, a MuJoCo model generated from it, and
// random in-range states.
#pragma once

#include <random>

#include "model/mjcf.hpp"
#include "model/planar_model.hpp"
#include "model/robot_description.hpp"
#include "sim/mujoco_loader.hpp"

namespace stride::model::testing {

/// config/robot/stride.yaml as parsed by the library.
RobotDescription default_description();

/// A MuJoCo model and data generated from `robot`.
struct Sim {
  sim::MjModelPtr model;
  sim::MjDataPtr data;
};
Sim make_sim(const RobotDescription& robot, const MjcfOptions& options = {});

/// A configuration with every joint (boom included) inside its range, and x in [-1, 1] m.
Vector7 random_configuration(std::mt19937& rng, const RobotDescription& robot);
/// Velocities uniform in [-max, max] on every DOF.
Vector7 random_velocity(std::mt19937& rng, double max_speed);

/// Sets qpos/qvel and runs mj_forward.
void set_state(const Sim& sim, const Vector7& q, const Vector7& qd);

/// MuJoCo's world position of a site, as planar (x, z).
Vector2 site_xz(const Sim& sim, std::string_view site);
/// MuJoCo's translational Jacobian of a site, x and z rows.
Jacobian2 site_jacobian(const Sim& sim, std::string_view site);

}  // namespace stride::model::testing
