// The simulated sensors reach the controller as on the robot: through the host's own pitch filter
// (sensing/), with the constant encoder zero and IMU bias errors of the run's seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <vector>

#include "../support/exact_calibration.hpp"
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

std::vector<double> Errors(const MujocoBackend& b) {
  const SensorErrors& e = b.sensor_errors();
  std::vector<double> v(e.encoder_zero_rad.begin(), e.encoder_zero_rad.end());
  v.push_back(e.pelvis_gyro_bias_radps);
  v.insert(v.end(), e.pelvis_accel_bias_mps2.begin(), e.pelvis_accel_bias_mps2.end());
  v.push_back(e.boom_gyro_bias_radps);
  return v;
}

// Drawn once per seed from its own stream, with the description's spreads, and in the telemetry.
TEST(HostSensing, SensorErrorsAreDrawnPerSeed) {
  const World w = LoadWorld(kRigidWalk);
  const MujocoBackend a(w.robot, w.rig, w.sim, 1), b(w.robot, w.rig, w.sim, 1),
      c(w.robot, w.rig, w.sim, 2);
  const std::vector<double> ea = Errors(a), ec = Errors(c);
  EXPECT_EQ(ea, Errors(b));
  ASSERT_EQ(ea.size(), 9u);
  for (std::size_t k = 0; k < ea.size(); ++k) {
    EXPECT_NE(ea[k], ec[k]) << k;
    EXPECT_NE(ea[k], 0.0) << k;
  }
  // The same draw as the sensor model's, from SeedStream::kSensorErrors with the shipped spreads.
  const model::SensorSpec& sp = w.robot.sensors;
  const SensorErrors direct =
      draw_sensor_errors({sp.encoder_zero_offset_std_rad, sp.pelvis_imu.gyro_bias_std_radps,
                          sp.pelvis_imu.accel_bias_std_mps2, sp.boom_imu.gyro_bias_std_radps},
                         stream_seed(1, SeedStream::kSensorErrors));
  EXPECT_EQ(direct.encoder_zero_rad, a.sensor_errors().encoder_zero_rad);
  EXPECT_EQ(direct.pelvis_accel_bias_mps2, a.sensor_errors().pelvis_accel_bias_mps2);
  const auto names = a.telemetry_names();
  const auto values = a.telemetry();
  for (int j = 0; j < kNumJoints; ++j) {
    const std::string name = "encoder_zero_" + std::string(kJointNames[j]) + "_rad";
    const auto it = std::find(names.begin(), names.end(), name);
    ASSERT_NE(it, names.end()) << name;
    EXPECT_EQ(values[it - names.begin()], ea[j]) << name;
  }
  EXPECT_EQ(values[kTelPelvisAccelBias + 2], ea[7]);
  EXPECT_EQ(values[kTelBoomGyroBias], ea[8]);
}

TEST(HostSensing, ZeroSpreadOrExactSensorsGiveNoErrors) {
  const World zero = LoadWorld(kRigidWalk, test::ExactCalibrationSets());
  for (double v : Errors(MujocoBackend(zero.robot, zero.rig, zero.sim, 3))) EXPECT_EQ(v, 0.0);
  const World exact = LoadWorld(kRigidWalk, {{"sim.sensors.noise", "false"}});
  ASSERT_GT(exact.robot.sensors.encoder_zero_offset_std_rad, 0.0);
  for (double v : Errors(MujocoBackend(exact.robot, exact.rig, exact.sim, 3))) EXPECT_EQ(v, 0.0);
}

// The observation carries the drawn errors: held still in the air, each encoder reports the true
// angle minus its drawn zero (to within a count), and the IMUs' means are truth plus the biases.
// Spreads large enough that every error is many counts and many noise sigmas.
TEST(HostSensing, TheObservationShowsTheDrawnErrors) {
  const World w = LoadWorld(
      kRigidWalk, {{"robot.sensors.encoder_zero_offset_std_rad", "0.05"},
                   {"robot.sensors.pelvis_imu.gyro_bias_std_radps", "0.05"},
                   {"robot.sensors.boom_imu.gyro_bias_std_radps", "0.05"},
                   {"robot.sensors.pelvis_imu.accel_bias_std_mps2", "[0.49, 0.49, 0.78]"}});
  MujocoBackend backend(w.robot, w.rig, w.sim, w.seed);
  const SensorErrors e = backend.sensor_errors();
  const double count_rad = 2.0 * std::numbers::pi / w.robot.sensors.encoder_counts_per_rev;
  std::array<double, 3> accel_sum{};
  double gyro_sum = 0.0, boom_sum = 0.0;
  int n = 0;
  double first_pitch_rad = 0.0;
  for (int i = 0; i < 400; ++i) {  // 0.4 s: held still in the air (start.hold_s 0.5)
    const Observation o = backend.read();
    if (i == 0) first_pitch_rad = o.pelvis_pitch_rad;
    const Diagnostics& d = *backend.diagnostics();
    for (int j = 0; j < kNumJoints && (i == 0 || i >= 300); ++j) {
      ASSERT_GT(std::abs(e.encoder_zero_rad[j]), 3.0 * count_rad) << j;
      // counts = floor((q - zero) / count): the reported angle is q - zero - [0, 1) count. At the
      // start exactly; later the servo has moved the joint to where it reads 0 and it stands
      // still there (the report is up to 2 ms old).
      const double error = d.q_rad[j] - o.joint_position_rad[j] - e.encoder_zero_rad[j];
      const double slack = i == 0 ? 1e-6 : 2e-4;
      EXPECT_GT(error, -slack) << "joint " << j << " cycle " << i;
      EXPECT_LT(error, count_rad + slack) << "joint " << j << " cycle " << i;
    }
    if (i >= 100) {
      gyro_sum += o.pelvis_pitch_rate_radps;  // true rate 0: held
      boom_sum += o.boom_forward_speed_mps;
      for (int k = 0; k < 3; ++k) accel_sum[k] += o.pelvis_accel_mps2[k];
      ++n;
    }
    backend.write(Stand());
  }
  const double g = w.sim.mjcf.gravity_mps2;
  const model::ImuNoise& imu = w.robot.sensors.pelvis_imu;
  EXPECT_NEAR(gyro_sum / n, e.pelvis_gyro_bias_radps, 5.0 * imu.gyro_noise_radps / std::sqrt(n));
  EXPECT_NEAR(accel_sum[0] / n, e.pelvis_accel_bias_mps2[0],
              5.0 * imu.accel_noise_mps2 / std::sqrt(n));
  EXPECT_NEAR(accel_sum[2] / n, g + e.pelvis_accel_bias_mps2[2],
              5.0 * imu.accel_noise_mps2 / std::sqrt(n));
  EXPECT_NEAR(boom_sum / n, w.robot.boom.radius_m * e.boom_gyro_bias_radps,
              w.robot.boom.radius_m * 5.0 * w.robot.sensors.boom_imu.gyro_noise_radps /
                  std::sqrt(n) * 3.0);  // x3: the low-pass correlates the samples
  // The filter started from the biased accelerometer's pitch: the level robot looked tilted.
  EXPECT_NEAR(first_pitch_rad,
              std::atan2(-e.pelvis_accel_bias_mps2[0], g + e.pelvis_accel_bias_mps2[2]), 0.01);
  // Seed 1 draws 0.14 m/s^2 on x at this spread: 0.014 rad, several times the noise
  // (0.03 / 9.81 = 0.003 rad).
  EXPECT_GT(std::abs(first_pitch_rad), 0.009);
}

}  // namespace
}  // namespace stride::sim
