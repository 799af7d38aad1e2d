#include "model_test_support.hpp"

#include <gtest/gtest.h>

#include <string>

namespace stride::model::testing {

RobotDescription default_description() {
  return load_robot_description(STRIDE_CONFIG_DIR "/robot/stride.yaml");
}

Sim make_sim(const RobotDescription& robot, const MjcfOptions& options) {
  Sim s;
  s.model = sim::load_mjcf_string(generate_mjcf(robot, options));
  s.data = sim::make_data(s.model.get());
  return s;
}

Vector7 random_configuration(std::mt19937& rng, const RobotDescription& robot) {
  const auto uniform = [&rng](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const auto in = [&uniform](const Range& r) { return uniform(r.min, r.max); };
  Vector7 q;
  q << uniform(-1.0, 1.0), in(robot.boom.z_range_m), in(robot.boom.pitch_range_rad),
      in(robot.hip_range_rad), in(robot.knee_range_rad), in(robot.hip_range_rad),
      in(robot.knee_range_rad);
  return q;
}

Vector7 random_velocity(std::mt19937& rng, double max_speed) {
  std::uniform_real_distribution<double> u(-max_speed, max_speed);
  Vector7 qd;
  for (int i = 0; i < kNq; ++i) qd[i] = u(rng);
  return qd;
}

void set_state(const Sim& sim, const Vector7& q, const Vector7& qd) {
  for (int i = 0; i < kNq; ++i) {
    sim.data->qpos[i] = q[i];
    sim.data->qvel[i] = qd[i];
  }
  mj_forward(sim.model.get(), sim.data.get());
}

namespace {
int site_id(const Sim& sim, std::string_view site) {
  const int id = mj_name2id(sim.model.get(), mjOBJ_SITE, std::string(site).c_str());
  EXPECT_GE(id, 0) << site;
  return id;
}
}  // namespace

Vector2 site_xz(const Sim& sim, std::string_view site) {
  const mjtNum* p = sim.data->site_xpos + 3 * site_id(sim, site);
  return {p[0], p[2]};
}

Jacobian2 site_jacobian(const Sim& sim, std::string_view site) {
  mjtNum jacp[3 * kNq];
  mj_jacSite(sim.model.get(), sim.data.get(), jacp, nullptr, site_id(sim, site));
  Jacobian2 j;
  for (int c = 0; c < kNq; ++c) {
    j(0, c) = jacp[c];
    j(1, c) = jacp[2 * kNq + c];
  }
  return j;
}

}  // namespace stride::model::testing
