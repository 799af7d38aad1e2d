// The integer servo and velocity estimator against the float reference model (joint_servo.h,
// velocity_estimator.h), and at the edges of their integer ranges.
#include "control/servo/fixed_servo.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace stride::servo {
namespace {

constexpr float kBus_V = 12.0f;

// goBILDA 5203 71.2:1 from its datasheet (as joint_servo_test.cpp); test fixture only.
MotorParams motor() {
  const float r = 12.0f / 9.2f;
  const float n = 71.2f;
  const float ke_n = (12.0f - 0.25f * r) / (84.0f * 2.0f * std::numbers::pi_v<float> / 60.0f);
  return MotorParams{r, 9.179f / 9.2f / n, ke_n / n, n, 12.0f};
}
JointLimits limits() { return JointLimits{-1.7f, 2.2f, 9.0f, 0.95f, 0.1f}; }
EncoderConfig encoder() { return EncoderConfig{1993.6f}; }

FixedJointLimits fixed_limits(const JointLimits& l = limits()) {
  return fixed_joint_limits_derive(l, encoder());
}
FixedMotorDrive fixed_drive(float bus = kBus_V) { return fixed_motor_drive_derive(motor(), bus); }

// The float command a fixed one stands for (the wire's resolutions).
ServoCommand to_float(const FixedServoCommand& c) {
  return ServoCommand{c.mode,
                      static_cast<float>(c.q_des_e4) * 1e-4f,
                      static_cast<float>(c.qd_des_mradps) * 1e-3f,
                      static_cast<float>(c.kp_cNm_per_rad) * 1e-2f,
                      static_cast<float>(c.kd_mNms_per_rad) * 1e-3f,
                      static_cast<float>(c.tau_ff_mNm) * 1e-3f};
}

TEST(FixedServo, DerivedConstantsForTheStrideMotor) {
  const FixedJointLimits l = fixed_limits();
  ASSERT_TRUE(l.valid);
  EXPECT_EQ(l.q_min_e4, -17000);
  EXPECT_EQ(l.q_max_e4, 22000);
  EXPECT_EQ(l.trip_lo_e4, -18000);
  EXPECT_EQ(l.trip_hi_e4, 23000);
  EXPECT_EQ(l.tau_max_uNm, 9000000);
  EXPECT_EQ(l.duty_max_e4, 9500);
  // 2 pi 1e4 / 1993.6 = 31.5169 units per count.
  EXPECT_NEAR(l.q_e4_per_count_q16 / 65536.0, 2.0 * std::numbers::pi * 1e4 / 1993.6, 1e-4);
  const FixedMotorDrive d = fixed_drive();
  ASSERT_TRUE(d.valid);
  const MotorDrive ref = motor_drive(motor(), kBus_V);
  const double b = ref.kt_n_Nm_per_A * ref.back_emf_V_per_radps / ref.resistance_ohm * 1e3;
  EXPECT_NEAR(std::ldexp(d.emf_uNm_per_mradps_qs, -d.emf_shift), b, b * 1e-4);
  EXPECT_GE(d.emf_uNm_per_mradps_qs, 8192);  // at least 13 significant bits
  const double k = ref.resistance_ohm / (ref.kt_n_Nm_per_A * kBus_V) * 1e-2;
  EXPECT_NEAR(std::ldexp(d.duty_e4_per_uNm_q32, -32), k, k * 1e-6);
  EXPECT_EQ(d.voltage_duty_limit_e4, 10000);
  EXPECT_EQ(fixed_drive(24.0f).voltage_duty_limit_e4, 5000);
}

TEST(FixedServo, AgreesWithTheFloatServoOverRandomInputs) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> angle(-20000, 25000), vel(-12000, 12000), kp(0, 6000),
      kd(0, 2000), ff(-3000, 3000), mode(0, 2);
  const FixedJointLimits fl = fixed_limits();
  const FixedMotorDrive fd = fixed_drive();
  const MotorDrive drive = motor_drive(motor(), kBus_V);
  int compared = 0, compared_flags = 0;
  for (int i = 0; i < 20000; ++i) {
    const FixedServoCommand c{
        static_cast<std::uint8_t>(mode(rng)), static_cast<std::int16_t>(angle(rng)),
        static_cast<std::int16_t>(vel(rng)),  static_cast<std::uint16_t>(kp(rng)),
        static_cast<std::uint16_t>(kd(rng)),  static_cast<std::int16_t>(ff(rng))};
    const auto q = static_cast<std::int16_t>(angle(rng));
    const auto qd = static_cast<std::int16_t>(vel(rng));
    // Position errors beyond 3.2767 rad saturate by design (ExtremeGains... covers them).
    const int q_des = std::clamp<int>(c.q_des_e4, fl.q_min_e4, fl.q_max_e4);
    if (c.mode == kModeActive && std::abs(q_des - q) > kFixedMax16) continue;
    ++compared;
    const FixedServoOutput f = fixed_servo_update(c, q, qd, fl, fd);
    const ServoOutput r = servo_update(to_float(c), q * 1e-4f, qd * 1e-3f, limits(), drive);
    // Rounding of the duty (0.5 unit) plus the constants' relative precision (~1e-4).
    ASSERT_NEAR(f.duty_e4, r.duty * 1e4f, 1.0 + 2e-4 * std::abs(r.duty * 1e4f))
        << "case " << i << " mode " << int(c.mode) << " q_des " << c.q_des_e4 << " qd_des "
        << c.qd_des_mradps << " kp " << c.kp_cNm_per_rad << " kd " << c.kd_mNms_per_rad << " ff "
        << c.tau_ff_mNm << " q " << q << " qd " << qd << " ref tau " << r.tau_cmd_Nm << " flags "
        << int(r.flags) << "/" << int(f.flags);
    ASSERT_NEAR(f.tau_cmd_uNm * 1e-6, r.tau_cmd_Nm, 1e-5 + 1e-6 * std::abs(r.tau_cmd_Nm));
    // Flags can differ only where the unclamped torque or duty sits at a clamp threshold.
    const ServoCommand rc = to_float(c);
    const float tau_raw = c.mode == kModeActive ? rc.kp * (q_des * 1e-4f - q * 1e-4f) +
                                                      rc.kd * (rc.qd_des - qd * 1e-3f) + rc.tau_ff
                                                : -rc.kd * qd * 1e-3f;
    const float tau = std::clamp(tau_raw, -9.0f, 9.0f);
    const float duty_raw = (drive.back_emf_V_per_radps * qd * 1e-3f +
                            drive.resistance_ohm * tau / drive.kt_n_Nm_per_A) /
                           kBus_V;
    const bool near_threshold =
        std::abs(std::abs(tau_raw) - 9.0f) < 1e-3f || std::abs(std::abs(duty_raw) - 0.95f) < 3e-4f;
    if (!near_threshold) {
      ASSERT_EQ(f.flags, r.flags) << "case " << i;
      ++compared_flags;
    }
  }
  EXPECT_GT(compared, 12000);
  EXPECT_GT(compared_flags, compared * 9 / 10);
}

TEST(FixedServo, ExtremeGainsAndErrorsSaturateWithTheRightSign) {
  const FixedJointLimits fl = fixed_limits();
  const FixedMotorDrive fd = fixed_drive();
  // Every product at its maximum, same sign: the exact sum overflows int32.
  FixedServoCommand c{kModeActive, 22000, 32767, 65535, 65535, 32767};
  FixedServoOutput o = fixed_servo_update(c, -18000, 0, fl, fd);
  EXPECT_EQ(o.tau_cmd_uNm, fl.tau_max_uNm);
  EXPECT_TRUE(o.flags & kFlagTorqueClamped);
  EXPECT_GT(o.duty_e4, 0);
  c = FixedServoCommand{kModeActive, -17000, -32767, 65535, 65535, -32767};
  o = fixed_servo_update(c, 23000, 0, fl, fd);
  EXPECT_EQ(o.tau_cmd_uNm, -fl.tau_max_uNm);
  EXPECT_LT(o.duty_e4, 0);
  // Opposite products of equal size cancel exactly, as in real arithmetic.
  c = FixedServoCommand{kModeActive, 22000, 0, 65535, 65535, 0};
  o = fixed_servo_update(c, 22000 - 32767 + 32767, 0, fl, fd);
  EXPECT_EQ(o.tau_cmd_uNm, 0);
  // The velocity error saturates at 32.767 rad/s instead of wrapping.
  c = FixedServoCommand{kModeActive, 0, 32767, 0, 100, 0};
  o = fixed_servo_update(c, 0, -32768, fl, fd);
  EXPECT_EQ(o.tau_cmd_uNm, 32767 * 100);
}

TEST(FixedServo, DampingDisabledAndPositionLimit) {
  const FixedJointLimits fl = fixed_limits();
  const FixedMotorDrive fd = fixed_drive();
  // Damping: tau = -kd qd, whatever the position terms say.
  FixedServoOutput o =
      fixed_servo_update({kModeDamping, 5000, 1000, 5000, 300, 2000}, 0, 2000, fl, fd);
  EXPECT_EQ(o.tau_cmd_uNm, -300 * 2000);
  // Disabled: duty 0, no torque.
  o = fixed_servo_update({kModeDisabled, 5000, 0, 5000, 300, 2000}, 0, 2000, fl, fd);
  EXPECT_EQ(o.duty_e4, 0);
  EXPECT_EQ(o.flags, 0);
  // Active past q_max + margin: damping and the flag; inside the margin: still active.
  o = fixed_servo_update({kModeActive, 22000, 0, 5000, 300, 0}, 23001, 2000, fl, fd);
  EXPECT_TRUE(o.flags & kFlagPositionLimit);
  EXPECT_EQ(o.tau_cmd_uNm, -300 * 2000);
  o = fixed_servo_update({kModeActive, 22000, 0, 5000, 300, 0}, 23000, 0, fl, fd);
  EXPECT_FALSE(o.flags & kFlagPositionLimit);
  EXPECT_EQ(o.tau_cmd_uNm, -1000 * 5000);  // q_des is clamped to q_max, error -0.1 rad
  // A saturated angle (encoder far outside the range) always trips, even with huge limits.
  JointLimits wide{-3.2767f, 3.2767f, 9.0f, 1.0f, 0.5f};
  const FixedJointLimits fw = fixed_limits(wide);
  ASSERT_TRUE(fw.valid);
  o = fixed_servo_update({kModeActive, 0, 0, 5000, 300, 0}, kFixedMax16, 0, fw, fd);
  EXPECT_TRUE(o.flags & kFlagPositionLimit);
  // So does a margin far wider than the range (a Config with 1e10 rad must not overflow).
  const FixedJointLimits huge = fixed_limits(JointLimits{-1.0f, 1.0f, 9.0f, 1.0f, 1e10f});
  ASSERT_TRUE(huge.valid);
  EXPECT_EQ(huge.trip_lo_e4, -(kFixedMax16 - 1));
  EXPECT_EQ(huge.trip_hi_e4, kFixedMax16 - 1);
}

TEST(FixedServo, InvalidModeOrConfigurationIsZeroDutyAndFlagged) {
  const FixedJointLimits fl = fixed_limits();
  const FixedMotorDrive fd = fixed_drive();
  FixedServoOutput o = fixed_servo_update({3, 0, 0, 5000, 300, 2000}, 0, 0, fl, fd);
  EXPECT_EQ(o.flags, kFlagInvalidInput);
  EXPECT_EQ(o.duty_e4, 0);
  const FixedServoCommand ok{kModeActive, 1000, 0, 5000, 300, 0};
  EXPECT_EQ(fixed_servo_update(ok, 0, 0, FixedJointLimits{}, fd).flags, kFlagInvalidInput);
  EXPECT_EQ(fixed_servo_update(ok, 0, 0, fl, FixedMotorDrive{}).flags, kFlagInvalidInput);
  // What the derive functions refuse.
  EXPECT_FALSE(fixed_limits(JointLimits{-3.3f, 1.0f, 9.0f, 1.0f, 0.1f}).valid);     // beyond int16
  EXPECT_FALSE(fixed_limits(JointLimits{-1.0f, 1.0f, 2000.0f, 1.0f, 0.1f}).valid);  // tau_max
  EXPECT_FALSE(fixed_limits(JointLimits{1.0f, -1.0f, 9.0f, 1.0f, 0.1f}).valid);     // inverted
  EXPECT_FALSE(fixed_joint_limits_derive(limits(), EncoderConfig{0.0f}).valid);
  EXPECT_FALSE(fixed_drive(0.0f).valid);
  EXPECT_FALSE(fixed_drive(-12.0f).valid);
  MotorParams m = motor();
  m.resistance_ohm = 0.0f;
  EXPECT_FALSE(fixed_motor_drive_derive(m, kBus_V).valid);
}

TEST(FixedServo, CountsToAngleMatchesTheFloatConversionAndSaturates) {
  const FixedJointLimits fl = fixed_limits();
  for (std::int32_t c = -1100; c <= 1100; ++c) {
    const float ref = counts_to_rad(c, encoder()) * 1e4f;
    if (std::abs(ref) < 32767.0f) {
      ASSERT_NEAR(fixed_counts_to_angle_e4(c, fl), ref, 0.51) << c;
    } else {
      ASSERT_EQ(fixed_counts_to_angle_e4(c, fl), ref > 0 ? kFixedMax16 : -kFixedMax16) << c;
    }
  }
  EXPECT_EQ(fixed_counts_to_angle_e4(INT32_MAX, fl), kFixedMax16);
  EXPECT_EQ(fixed_counts_to_angle_e4(INT32_MIN, fl), -kFixedMax16);
  EXPECT_EQ(angle_e4_from_rad(std::nanf("")), 0);
  EXPECT_EQ(angle_e4_from_rad(10.0f), kFixedMax16);
  EXPECT_EQ(velocity_mradps_from_radps(-1e9f), -kFixedMax16);
  EXPECT_EQ(velocity_mradps_from_radps(0.0125f), 13);
}

// ---- Velocity estimator -----------------------------------------------------------------------

FixedVelocityParams velocity_params(std::uint8_t window, float cutoff_hz, float period_s = 1e-3f) {
  return fixed_velocity_derive(VelocityEstimatorParams{cutoff_hz, window}, encoder(), period_s);
}

TEST(FixedVelocity, ConstantSpeedIsExactAfterTheWindowFills) {
  const FixedVelocityParams p = velocity_params(10, 0.0f);
  ASSERT_TRUE(p.valid);
  FixedVelocityEstimator est;
  fixed_velocity_reset(est, 100);
  // 3 counts per 1 ms period: 3 * 2 pi / 1993.6 / 1e-3 = 9.455 rad/s.
  std::int32_t c = 100;
  for (int k = 0; k < 30; ++k) fixed_velocity_update(est, p, c += 3, 1);
  const double expect = 3.0 * 2.0 * std::numbers::pi / 1993.6 / 1e-3;
  EXPECT_NEAR(fixed_velocity_mradps(est) * 1e-3, expect, 1e-3);
  // After a reset the window reads the reset count: k of W periods of motion read k / W.
  fixed_velocity_reset(est, 0);
  fixed_velocity_update(est, p, 3, 1);
  EXPECT_NEAR(fixed_velocity_mradps(est) * 1e-3, expect / 10.0, 1e-3);
  for (int k = 2; k <= 10; ++k) fixed_velocity_update(est, p, 3 * k, 1);
  EXPECT_NEAR(fixed_velocity_mradps(est) * 1e-3, expect, 1e-3);
}

TEST(FixedVelocity, LateCycleFillsTheMissedPeriod) {
  const FixedVelocityParams p = velocity_params(4, 0.0f);
  FixedVelocityEstimator est;
  fixed_velocity_reset(est, 0);
  std::int32_t c = 0;
  for (int k = 0; k < 10; ++k) fixed_velocity_update(est, p, c += 2, 1);
  const int16_t steady = fixed_velocity_mradps(est);
  fixed_velocity_update(est, p, c += 4, 2);  // one tick skipped: 4 counts in 2 periods
  EXPECT_EQ(fixed_velocity_mradps(est), steady);
  for (int k = 0; k < 4; ++k) {
    fixed_velocity_update(est, p, c += 2, 1);
    EXPECT_EQ(fixed_velocity_mradps(est), steady);
  }
  // ticks = 0 (no new period) holds the estimate and the history.
  fixed_velocity_update(est, p, c + 1000, 0);
  EXPECT_EQ(fixed_velocity_mradps(est), steady);
  fixed_velocity_update(est, p, c += 2, 1);
  EXPECT_EQ(fixed_velocity_mradps(est), steady);
  // A stall of 3+ periods holds the estimate and restarts the window at the new count.
  fixed_velocity_update(est, p, c += 50, 5);
  EXPECT_EQ(fixed_velocity_mradps(est), steady);
  fixed_velocity_update(est, p, c, 1);
  EXPECT_EQ(fixed_velocity_mradps(est), 0);  // no motion since the restart
}

TEST(FixedVelocity, FilteredStepFollowsTheFloatEstimator) {
  const float period = 1e-3f;
  const FixedVelocityParams p = velocity_params(10, 100.0f, period);
  ASSERT_LT(p.alpha_q12, 4096);
  FixedVelocityEstimator est;
  fixed_velocity_reset(est, 0);
  VelocityEstimator ref{};
  const VelocityEstimatorParams rp{100.0f, 10};
  velocity_estimator_reset(ref, 0.0f);
  std::int32_t c = 0;
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    c += k < 100 ? 0 : (k < 200 ? 2 : -1);  // at rest, 6.3 rad/s, then -3.15 rad/s
    fixed_velocity_update(est, p, c, 1);
    velocity_estimator_update(ref, rp, counts_to_rad(c, encoder()), period);
    worst = std::max(worst, std::abs(fixed_velocity_mradps(est) * 1e-3 - ref.qd_radps));
  }
  EXPECT_LT(worst, 3e-3);  // rad/s: the rounding of the 1/8 mrad/s state, a few units
}

TEST(FixedVelocity, EncoderJumpSaturatesInsteadOfOverflowing) {
  const FixedVelocityParams p = velocity_params(1, 0.0f);
  FixedVelocityEstimator est;
  fixed_velocity_reset(est, 0);
  fixed_velocity_update(est, p, 2000000000, 1);
  // The largest whole-count difference within 32.767 rad/s: 10 counts per ms, 31.5 rad/s.
  EXPECT_EQ(fixed_velocity_mradps(est), 31517);
  fixed_velocity_update(est, p, -2000000000, 1);
  EXPECT_EQ(fixed_velocity_mradps(est), -31517);
  // A window whose one count is already beyond 32.767 rad/s is refused.
  EXPECT_FALSE(velocity_params(1, 0.0f, 1e-6f).valid);
  EXPECT_FALSE(velocity_params(10, 0.0f, 0.0f).valid);
}

TEST(FixedServo, SetPointIsExtrapolatedWithItsVelocityBetweenCommands) {
  const FixedVelocityParams p = velocity_params(10, 100.0f);    // 1 ms periods
  ASSERT_EQ(p.e4_per_mradps_period_q16, 655);                   // 0.01 units per mrad/s and ms
  const FixedServoCommand c{kModeActive, 1000, 1000, 0, 0, 0};  // 0.1 rad moving at 1 rad/s
  EXPECT_EQ(fixed_extrapolate_q_des(c, 0, p), 1000);
  EXPECT_EQ(fixed_extrapolate_q_des(c, 1, p), 1010);  // + 1 mrad after 1 ms
  EXPECT_EQ(fixed_extrapolate_q_des(c, 4, p), 1040);
  // Held after kFixedExtrapolateMaxPeriods: a lost link does not run the set-point away.
  EXPECT_EQ(fixed_extrapolate_q_des(c, 200, p), 1000 + 10 * kFixedExtrapolateMaxPeriods);
  const FixedServoCommand back{kModeActive, -32000, -32767, 0, 0, 0};
  EXPECT_EQ(fixed_extrapolate_q_des(back, 200, p), -kFixedMax16);  // saturates, never wraps
}

}  // namespace
}  // namespace stride::servo
