// The host's fault checks, shared by HardwareRobot and the simulation: what each one trips on,
// and what it lets through.
#include "sensing/host_checks.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace stride::sensing {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

PlausibilityLimits Limits() {
  PlausibilityLimits l;
  l.joint_min_rad = {-1.7, -1.7, -1.7, -1.7};
  l.joint_max_rad = {1.7, 2.2, 1.7, 2.2};
  l.joint_range_margin_rad = 0.5;
  l.max_joint_speed_radps = 30.0;
  return l;
}

Observation Standing() {
  Observation o;
  o.joint_position_rad = {0.3, 0.6, -0.3, 0.6};
  o.pelvis_accel_mps2 = {0.0, 0.0, 9.81};
  return o;
}

TEST(Plausibility, AStandingRobotIsPlausible) {
  std::string why;
  EXPECT_TRUE(plausible(Standing(), Limits(), why)) << why;
  EXPECT_TRUE(why.empty());
}

TEST(Plausibility, JointAngleBeyondRangePlusMarginNamesTheJoint) {
  Observation o = Standing();
  o.joint_position_rad[kRightKnee] = 2.69;  // 2.2 + 0.5 margin: still inside
  std::string why;
  EXPECT_TRUE(plausible(o, Limits(), why)) << why;
  o.joint_position_rad[kRightKnee] = 2.71;
  EXPECT_FALSE(plausible(o, Limits(), why));
  EXPECT_EQ(why, "right_knee angle 2.710 rad outside its range + margin (zero lost?)");
  o = Standing();
  o.joint_position_rad[kLeftHip] = -2.21;
  EXPECT_FALSE(plausible(o, Limits(), why));
  EXPECT_NE(why.find("left_hip angle -2.210 rad"), std::string::npos) << why;
}

TEST(Plausibility, JointSpeedAboveTheLimitOrNaN) {
  Observation o = Standing();
  o.joint_velocity_radps[kLeftKnee] = -30.0;
  std::string why;
  EXPECT_TRUE(plausible(o, Limits(), why)) << why;
  o.joint_velocity_radps[kLeftKnee] = -30.7;
  EXPECT_FALSE(plausible(o, Limits(), why));
  EXPECT_EQ(why, "left_knee speed -30.7 rad/s implausible");
  o.joint_velocity_radps[kLeftKnee] = kNaN;
  EXPECT_FALSE(plausible(o, Limits(), why));
  EXPECT_EQ(why, "left_knee velocity is NaN (firmware estimator invalid)");
}

TEST(Plausibility, EveryImuValueMustBeFinite) {
  for (int k = 0; k < 6; ++k) {
    Observation o = Standing();
    double* values[] = {&o.pelvis_pitch_rad,     &o.pelvis_pitch_rate_radps,
                        &o.pelvis_accel_mps2[0], &o.pelvis_accel_mps2[1],
                        &o.pelvis_accel_mps2[2], &o.boom_forward_speed_mps};
    *values[k] = kNaN;
    std::string why;
    EXPECT_FALSE(plausible(o, Limits(), why)) << k;
    EXPECT_EQ(why, "IMU value is NaN") << k;
  }
}

TEST(GyroSaturation, TripsBeyond98PercentOfTheRange) {
  const double range = 500.0 * 3.14159265358979 / 180.0;  // 8.727 rad/s
  const std::array<double, 3> below = {0.0, 0.979 * range, 0.0};
  const std::array<double, 3> above = {0.0, -0.981 * range, 0.0};
  EXPECT_FALSE(gyro_saturated(below, range));
  EXPECT_TRUE(gyro_saturated(above, range));
  const double one_axis = range;  // the simulation checks the one axis it simulates
  EXPECT_TRUE(gyro_saturated({&one_axis, 1}, range));
  const double nan = kNaN;  // plausible() reports a NaN, not this check
  EXPECT_FALSE(gyro_saturated({&nan, 1}, range));
}

TEST(FailedReads, OnlyMaxFailedInARowLoseTheDevice) {
  FailedReads reads(3);
  EXPECT_FALSE(reads.fail());
  EXPECT_FALSE(reads.fail());
  reads.ok();  // a good read in between: two isolated glitches
  EXPECT_FALSE(reads.fail());
  EXPECT_FALSE(reads.fail());
  EXPECT_TRUE(reads.fail());
  EXPECT_EQ(reads.count(), 3);
}

}  // namespace
}  // namespace stride::sensing
