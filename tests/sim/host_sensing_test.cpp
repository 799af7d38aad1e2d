// The simulated sensors reach the controller as on the robot: through the host's own pitch filter
// (sensing/).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "sensing/estimators.hpp"
#include "sim/mujoco_backend.hpp"
#include "world.hpp"

namespace stride::sim {
namespace {

namespace fs = std::filesystem;

const fs::path kRigidWalk = fs::path(STRIDE_CONFIG_DIR) / "scenarios" / "rigid_walk.yaml";

JointCommand Stand() {
  JointCommand c;
  c.mode = JointMode::kActive;
  for (int j = 0; j < kNumJoints; ++j) {
    c.kp_Nm_per_rad[j] = 10.0;
    c.kd_Nms_per_rad[j] = 0.1;
  }
  return c;
}

// The observation's pitch is the hardware's orientation filter run on the observation's own
// gyro and accelerometer samples, one update per control cycle: a PitchFilter fed with them
// reproduces it to the last bit, held in the air and standing after the release.
TEST(HostSensing, PitchIsTheHardwaresFilterOnTheSimulatedImu) {
  const World w = LoadWorld(kRigidWalk);
  MujocoBackend backend(w.robot, w.rig, w.sim, w.seed);
  const model::OrientationFilterSpec& f = w.robot.sensors.orientation_filter;
  sensing::PitchFilter filter(
      {f.kp_per_s, f.ki_per_s2, f.accel_gate_mps2, w.sim.mjcf.gravity_mps2});
  double max_true_error = 0.0;
  for (int i = 0; i < 1500; ++i) {
    const Observation o = backend.read();
    if (i == 0) filter.reset(o.pelvis_accel_mps2);
    ASSERT_EQ(o.pelvis_pitch_rad,
              filter.update(o.pelvis_accel_mps2, o.pelvis_pitch_rate_radps, w.sim.control_period_s))
        << "cycle " << i;
    max_true_error =
        std::max(max_true_error, std::abs(o.pelvis_pitch_rad - backend.diagnostics()->pitch_rad));
    backend.write(Stand());
  }
  // Not the true pitch: the filter lags, and follows the accelerometer's linear accelerations.
  EXPECT_GT(max_true_error, 1e-4);
  EXPECT_LT(max_true_error, 0.1);
}

}  // namespace
}  // namespace stride::sim
