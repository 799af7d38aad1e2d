// The host's sensor processing shared by the hardware and the simulation: the pelvis pitch
// filter, the boom's forward speed, the foot-switch debouncer.
#include "sensing/estimators.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace stride::sensing {
namespace {

constexpr double kG = 9.80665;

std::array<double, 3> AccelAtPitch(double pitch) {
  return {-kG * std::sin(pitch), 0.0, kG * std::cos(pitch)};
}

TEST(PitchFilter, StartsFromGravityAndRemovesAGyroBias) {
  PitchFilterParams p;
  p.gravity_mps2 = kG;
  p.kp_per_s = 2.0;
  p.ki_per_s2 = 1.0;  // error dynamics s^2 + 2 s + 1: critically damped, 1 s time constant
  PitchFilter f(p);
  f.reset(AccelAtPitch(0.1));
  EXPECT_NEAR(f.pitch_rad(), 0.1, 1e-12) << "nose down-forward is positive";
  // A residual gyro bias of 0.02 rad/s: pure integration would drift 1.2 rad in a minute.
  for (int k = 0; k < 20000; ++k) f.update(AccelAtPitch(0.1), 0.02, 0.001);
  EXPECT_NEAR(f.pitch_rad(), 0.1, 1e-4);
  EXPECT_NEAR(f.bias_radps(), 0.02, 1e-4);
}

TEST(PitchFilter, FollowsTheGyroThroughImpacts) {
  PitchFilterParams p;
  p.gravity_mps2 = kG;
  PitchFilter f(p);
  f.reset(AccelAtPitch(0.0));
  // 0.1 s of 1 rad/s rotation while the accelerometer reads a saturated impact (4 g): gated out.
  ASSERT_LT(p.accel_gate_mps2, 3.0 * kG);
  for (int k = 0; k < 100; ++k) f.update({0.0, 0.0, 4.0 * kG}, 1.0, 0.001);
  EXPECT_NEAR(f.pitch_rad(), 0.1, 1e-9);
}

// Walking shakes the pelvis: here a periodic acceleration whose horizontal part comes with a
// strong vertical one (as at push-off), zero mean over its period. The mean specific force is
// gravity, so the filter must end at the true pitch; the angle of each sample does not average
// to it (atan2 is not linear), nor does a gate on |a| that drops the large samples.
TEST(PitchFilter, ShakingThatAveragesToGravityLeavesNoBias) {
  PitchFilterParams p;
  p.gravity_mps2 = kG;
  p.kp_per_s = 0.5;
  p.ki_per_s2 = 0.05;
  const double pitch = 0.03, w = 2.0 * 3.14159265358979 / 0.3;  // a 0.3 s step
  auto shaken = [&](double t) {
    // World specific force: gravity + (a_x, a_z), a_x = 3 sin(wt), a_z = 6 sin(wt).
    const double fx = 3.0 * std::sin(w * t), fz = kG + 6.0 * std::sin(w * t);
    return std::array<double, 3>{fx * std::cos(pitch) - fz * std::sin(pitch), 0.0,
                                 fx * std::sin(pitch) + fz * std::cos(pitch)};
  };
  PitchFilter f(p);
  f.reset(AccelAtPitch(pitch));
  double sum = 0.0, sum_angle = 0.0;
  const int n = 60000, last = 30000;
  for (int k = 0; k < n; ++k) {
    const auto a = shaken(k * 0.001);
    f.update(a, 0.0, 0.001);
    if (k >= n - last) {
      sum += f.pitch_rad();
      sum_angle += PitchFilter::accel_pitch(a);
    }
  }
  EXPECT_NEAR(sum / last, pitch, 5e-4);
  // What a filter on the per-sample angle would converge to instead.
  EXPECT_GT(std::abs(sum_angle / last - pitch), 0.01);
}

TEST(BoomSpeed, YawRateTimesRadiusWithSignAndLowPass) {
  BoomSpeed b(1.3, -1.0, 20.0);
  EXPECT_NEAR(b.update(0.2, 0.001), -0.26, 1e-12) << "first sample passes through";
  for (int k = 0; k < 500; ++k) b.update(0.1, 0.001);
  EXPECT_NEAR(b.speed_mps(), -0.13, 1e-6);
  BoomSpeed step(1.3, 1.0, 20.0);
  step.update(0.0, 0.001);
  step.update(0.1, 0.001);
  EXPECT_GT(step.speed_mps(), 0.0);
  EXPECT_LT(step.speed_mps(), 0.13 * 0.2) << "low-pass: one 1 ms step moves ~12 %";
}

TEST(Debouncer, IgnoresBouncesShorterThanTheDebounceTime) {
  Debouncer d(0.004);
  double t = 0.0;
  auto tick = [&](bool raw) {  // one control cycle's GPIO read, as HardwareRobot passes it on
    t += 0.001;
    return d.update(raw, t);
  };
  EXPECT_FALSE(tick(false));
  // Bouncing contact: 2 ms high, 1 ms low, 2 ms high ...: never 4 ms stable.
  for (int k = 0; k < 5; ++k) {
    EXPECT_FALSE(tick(true));
    EXPECT_FALSE(tick(true));
    EXPECT_FALSE(tick(false));
  }
  // Held: pressed exactly 4 ms after the last edge.
  EXPECT_FALSE(tick(true));
  EXPECT_FALSE(tick(true));
  EXPECT_FALSE(tick(true));
  EXPECT_FALSE(tick(true));
  EXPECT_TRUE(tick(true));
  // A 1 ms release glitch is ignored; a real release is debounced too.
  EXPECT_TRUE(tick(false));
  EXPECT_TRUE(tick(true));
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(tick(false));
  EXPECT_FALSE(tick(false));
}

}  // namespace
}  // namespace stride::sensing
