#include "control/servo/joint_servo.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <numbers>

#include "core/types.hpp"

namespace stride::servo {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kBus_V = 12.0f;

static_assert(kModeDisabled == static_cast<std::uint8_t>(JointMode::kDisabled));
static_assert(kModeDamping == static_cast<std::uint8_t>(JointMode::kDamping));
static_assert(kModeActive == static_cast<std::uint8_t>(JointMode::kActive));

// goBILDA 5203 71.2:1 from its datasheet (see motor_model_test.cpp); test fixture only.
MotorParams motor() {
  const float r = 12.0f / 9.2f;
  const float n = 71.2f;
  const float ke_n = (12.0f - 0.25f * r) / (84.0f * 2.0f * std::numbers::pi_v<float> / 60.0f);
  return MotorParams{r, 9.179f / 9.2f / n, ke_n / n, n, 12.0f};
}

JointLimits limits() { return JointLimits{-1.7f, 2.2f, 9.0f, 0.95f, 0.1f}; }

ServoCommand active(float q_des, float qd_des, float kp, float kd, float tau_ff) {
  return ServoCommand{kModeActive, q_des, qd_des, kp, kd, tau_ff};
}

TEST(JointServo, ActivePdWithBackEmfCompensation) {
  const MotorParams m = motor();
  const ServoCommand cmd = active(0.3f, 0.5f, 40.0f, 1.0f, 0.2f);
  const float q = 0.25f, qd = -0.4f;
  const ServoOutput out = servo_update(cmd, q, qd, limits(), m, kBus_V);
  const float tau = 40.0f * (0.3f - q) + 1.0f * (0.5f - qd) + 0.2f;
  EXPECT_EQ(out.flags, 0u);
  EXPECT_FLOAT_EQ(out.tau_cmd_Nm, tau);
  EXPECT_FLOAT_EQ(out.voltage_V, torque_to_voltage(m, tau, qd));
  EXPECT_FLOAT_EQ(out.duty, torque_to_voltage(m, tau, qd) / kBus_V);
  // Through the motor physics at the measured speed, the commanded torque comes out.
  EXPECT_NEAR(voltage_to_torque(m, out.voltage_V, qd), tau, 1e-5f);
}

TEST(JointServo, FeedForwardTorqueIsDeliveredAtSpeed) {
  const MotorParams m = motor();
  for (float w = -6.0f; w <= 6.0f; w += 1.0f) {
    const ServoOutput out =
        servo_update(active(0.0f, w, 0.0f, 0.0f, 1.5f), 0.0f, w, limits(), m, kBus_V);
    ASSERT_EQ(out.flags & kFlagDutySaturated, 0u) << w;
    EXPECT_NEAR(voltage_to_torque(m, out.voltage_V, w), 1.5f, 1e-5f) << w;
  }
}

TEST(JointServo, DesiredPositionIsClampedIntoLimits) {
  const ServoOutput out =
      servo_update(active(3.0f, 0.0f, 2.0f, 0.0f, 0.0f), 2.0f, 0.0f, limits(), motor(), kBus_V);
  EXPECT_FLOAT_EQ(out.tau_cmd_Nm, 2.0f * (2.2f - 2.0f));
  EXPECT_EQ(out.flags, 0u);
}

TEST(JointServo, TorqueClampSetsFlag) {
  ServoOutput out =
      servo_update(active(1.0f, 0.0f, 40.0f, 0.0f, 0.0f), 0.0f, 0.0f, limits(), motor(), kBus_V);
  EXPECT_FLOAT_EQ(out.tau_cmd_Nm, 9.0f);
  EXPECT_TRUE(out.flags & kFlagTorqueClamped);
  out = servo_update(active(-1.0f, 0.0f, 40.0f, 0.0f, 0.0f), 0.0f, 0.0f, limits(), motor(), kBus_V);
  EXPECT_FLOAT_EQ(out.tau_cmd_Nm, -9.0f);
  EXPECT_TRUE(out.flags & kFlagTorqueClamped);
}

TEST(JointServo, DutySaturatesAtDutyMax) {
  JointLimits lim = limits();
  lim.duty_max = 0.5f;
  const ServoOutput out =
      servo_update(active(0.0f, 0.0f, 0.0f, 0.0f, 8.0f), 0.0f, 0.0f, lim, motor(), kBus_V);
  EXPECT_FLOAT_EQ(out.duty, 0.5f);
  EXPECT_FLOAT_EQ(out.voltage_V, 6.0f);
  EXPECT_FLOAT_EQ(out.tau_cmd_Nm, 8.0f);
  EXPECT_TRUE(out.flags & kFlagDutySaturated);
  EXPECT_FALSE(out.flags & kFlagTorqueClamped);
}

TEST(JointServo, VoltageNeverExceedsMotorRatingOnAHigherBus) {
  JointLimits lim = limits();
  lim.duty_max = 1.0f;
  const ServoOutput out =
      servo_update(active(0.0f, 0.0f, 0.0f, 0.0f, -9.0f), 0.0f, -3.0f, lim, motor(), 16.0f);
  EXPECT_FLOAT_EQ(out.duty, -0.75f);
  EXPECT_FLOAT_EQ(out.voltage_V, -12.0f);
  EXPECT_TRUE(out.flags & kFlagDutySaturated);
}

TEST(JointServo, DampingModeIgnoresPositionTerms) {
  const MotorParams m = motor();
  const ServoCommand cmd{kModeDamping, 1.0f, 3.0f, 40.0f, 0.8f, 2.0f};
  const ServoOutput out = servo_update(cmd, 0.0f, 2.0f, limits(), m, kBus_V);
  EXPECT_FLOAT_EQ(out.tau_cmd_Nm, -1.6f);
  EXPECT_EQ(out.flags, 0u);
  EXPECT_NEAR(voltage_to_torque(m, out.voltage_V, 2.0f), -1.6f, 1e-5f);
}

TEST(JointServo, DisabledIsZeroDutyAndLeavesBackEmfBraking) {
  const MotorParams m = motor();
  const ServoCommand cmd{kModeDisabled, 1.0f, 3.0f, 40.0f, 0.8f, 2.0f};
  const ServoOutput out = servo_update(cmd, 0.5f, 2.0f, limits(), m, kBus_V);
  EXPECT_EQ(out.duty, 0.0f);
  EXPECT_EQ(out.voltage_V, 0.0f);
  EXPECT_EQ(out.tau_cmd_Nm, 0.0f);
  EXPECT_EQ(out.flags, 0u);
  // The braked winding (V = 0) still damps the joint.
  EXPECT_NEAR(voltage_to_torque(m, out.voltage_V, 2.0f), -2.0f * back_emf_damping_Nms_per_rad(m),
              1e-6f);
}

TEST(JointServo, NonFiniteInputGivesSafeOutput) {
  const float bad_values[] = {kNaN, kInf, -kInf};
  for (float bad : bad_values) {
    for (int field = 0; field < 8; ++field) {
      ServoCommand cmd = active(0.1f, 0.0f, 40.0f, 1.0f, 0.5f);
      float q = 0.0f, qd = 0.0f, bus = kBus_V;
      switch (field) {
        case 0:
          cmd.q_des = bad;
          break;
        case 1:
          cmd.qd_des = bad;
          break;
        case 2:
          cmd.kp = bad;
          break;
        case 3:
          cmd.kd = bad;
          break;
        case 4:
          cmd.tau_ff = bad;
          break;
        case 5:
          q = bad;
          break;
        case 6:
          qd = bad;
          break;
        default:
          bus = bad;
          break;
      }
      const ServoOutput out = servo_update(cmd, q, qd, limits(), motor(), bus);
      EXPECT_EQ(out.duty, 0.0f) << field << " " << bad;
      EXPECT_EQ(out.voltage_V, 0.0f) << field;
      EXPECT_EQ(out.tau_cmd_Nm, 0.0f) << field;
      EXPECT_EQ(out.flags, kFlagInvalidInput) << field;
    }
  }
}

TEST(JointServo, OutOfDomainInputGivesSafeOutput) {
  const ServoCommand ok = active(0.1f, 0.0f, 40.0f, 1.0f, 0.5f);
  ServoCommand cmd = ok;
  cmd.mode = 3;
  EXPECT_EQ(servo_update(cmd, 0.0f, 0.0f, limits(), motor(), kBus_V).flags, kFlagInvalidInput);
  cmd = ok;
  cmd.kp = -1.0f;
  EXPECT_EQ(servo_update(cmd, 0.0f, 0.0f, limits(), motor(), kBus_V).flags, kFlagInvalidInput);
  cmd = ok;
  cmd.kd = -0.1f;
  EXPECT_EQ(servo_update(cmd, 0.0f, 0.0f, limits(), motor(), kBus_V).flags, kFlagInvalidInput);
  EXPECT_EQ(servo_update(ok, 0.0f, 0.0f, limits(), motor(), 0.0f).flags, kFlagInvalidInput);
  EXPECT_EQ(servo_update(ok, 0.0f, 0.0f, limits(), motor(), -12.0f).flags, kFlagInvalidInput);
  JointLimits lim = limits();
  lim.duty_max = 1.5f;
  EXPECT_EQ(servo_update(ok, 0.0f, 0.0f, lim, motor(), kBus_V).flags, kFlagInvalidInput);
  lim = limits();
  lim.q_min_rad = 3.0f;
  EXPECT_EQ(servo_update(ok, 0.0f, 0.0f, lim, motor(), kBus_V).flags, kFlagInvalidInput);
  MotorParams m = motor();
  m.resistance_ohm = 0.0f;
  EXPECT_EQ(servo_update(ok, 0.0f, 0.0f, limits(), m, kBus_V).flags, kFlagInvalidInput);
  // Finite but overflowing gains: inf torque is not clamped into a plausible one.
  cmd = active(1.0f, 0.0f, 3e38f, 0.0f, 0.0f);
  const ServoOutput out = servo_update(cmd, -1.0f, 0.0f, limits(), motor(), kBus_V);
  EXPECT_EQ(out.flags, kFlagInvalidInput);
  EXPECT_EQ(out.duty, 0.0f);
}

TEST(JointServo, PositionLimitViolationFallsBackToDamping) {
  const ServoCommand cmd = active(0.0f, 0.0f, 40.0f, 0.5f, 1.0f);
  // Inside the margin: still active.
  ServoOutput out = servo_update(cmd, 2.25f, 0.0f, limits(), motor(), kBus_V);
  EXPECT_EQ(out.flags & kFlagPositionLimit, 0u);
  EXPECT_LT(out.tau_cmd_Nm, -8.0f);
  // Beyond it: damping with kd, flagged.
  out = servo_update(cmd, 2.35f, 1.0f, limits(), motor(), kBus_V);
  EXPECT_TRUE(out.flags & kFlagPositionLimit);
  EXPECT_FLOAT_EQ(out.tau_cmd_Nm, -0.5f);
  out = servo_update(cmd, -1.85f, -2.0f, limits(), motor(), kBus_V);
  EXPECT_TRUE(out.flags & kFlagPositionLimit);
  EXPECT_FLOAT_EQ(out.tau_cmd_Nm, 1.0f);
  // Reported in the other modes too, without changing them.
  ServoCommand off = cmd;
  off.mode = kModeDisabled;
  out = servo_update(off, 2.35f, 1.0f, limits(), motor(), kBus_V);
  EXPECT_EQ(out.flags, kFlagPositionLimit);
  EXPECT_EQ(out.duty, 0.0f);
}

TEST(Encoder, CountsToRad) {
  const EncoderConfig enc{1993.6f};
  EXPECT_FLOAT_EQ(counts_to_rad(0, enc), 0.0f);
  EXPECT_FLOAT_EQ(counts_to_rad(1, enc), 2.0f * std::numbers::pi_v<float> / 1993.6f);
  EXPECT_FLOAT_EQ(counts_to_rad(-997, enc), -997.0f * 2.0f * std::numbers::pi_v<float> / 1993.6f);
  EXPECT_NEAR(counts_to_rad(19936, enc), 20.0f * std::numbers::pi_v<float>, 1e-5f);
  EXPECT_EQ(counts_to_rad(100, EncoderConfig{0.0f}), 0.0f);
  EXPECT_EQ(counts_to_rad(100, EncoderConfig{kNaN}), 0.0f);
}

// The servo's math before MotorDrive existed (torque_to_voltage inline, V / bus, limits from the
// raw MotorParams), as the reference the firmware-speed version must reproduce bit for bit.
ServoOutput reference_servo(const ServoCommand& cmd, float q, float qd, const JointLimits& lim,
                            const MotorParams& motor, float bus) {
  ServoOutput out = {0.0f, 0.0f, 0.0f, 0u};
  if (!detail::servo_inputs_valid(cmd, q, qd, lim, motor, bus)) {
    out.flags = kFlagInvalidInput;
    return out;
  }
  uint8_t mode = cmd.mode;
  if (q < lim.q_min_rad - lim.limit_margin_rad || q > lim.q_max_rad + lim.limit_margin_rad) {
    out.flags |= kFlagPositionLimit;
    if (mode == kModeActive) mode = kModeDamping;
  }
  if (mode == kModeDisabled) return out;
  float tau = mode == kModeActive
                  ? cmd.kp * (clamp_f(cmd.q_des, lim.q_min_rad, lim.q_max_rad) - q) +
                        cmd.kd * (cmd.qd_des - qd) + cmd.tau_ff
                  : -cmd.kd * qd;
  if (!is_finite(tau)) {
    out.flags |= kFlagInvalidInput;
    return out;
  }
  if (abs_f(tau) > lim.tau_max_Nm) {
    tau = tau > 0.0f ? lim.tau_max_Nm : -lim.tau_max_Nm;
    out.flags |= kFlagTorqueClamped;
  }
  const float v = torque_to_voltage(motor, tau, qd);
  const float limit = min_f(lim.duty_max, motor.voltage_limit_V / bus);
  float duty = v / bus;
  if (!is_finite(duty)) {
    out.flags |= kFlagInvalidInput;
    return out;
  }
  if (abs_f(duty) > limit) {
    duty = duty > 0.0f ? limit : -limit;
    out.flags |= kFlagDutySaturated;
  }
  out.duty = duty;
  out.voltage_V = duty * bus;
  out.tau_cmd_Nm = tau;
  return out;
}

TEST(JointServo, MotorDriveFormIsBitIdenticalToTheInlineMath) {
  std::uint32_t state = 12345u;
  auto uniform = [&](float lo, float hi) {
    state = state * 1664525u + 1013904223u;
    return lo + (hi - lo) * static_cast<float>(state >> 8) / 16777216.0f;
  };
  const MotorParams motor = {1.3043f, 0.99772f / 71.2f, 1.3271f / 71.2f, 71.2f, 12.0f};
  for (int i = 0; i < 200000; ++i) {
    const ServoCommand cmd = {static_cast<std::uint8_t>(i % 3),
                              uniform(-2.0f, 2.0f),
                              uniform(-10.0f, 10.0f),
                              uniform(0.0f, 60.0f),
                              uniform(0.0f, 2.0f),
                              uniform(-5.0f, 5.0f)};
    const JointLimits lim = {-1.7f, 2.2f, uniform(0.0f, 10.0f), uniform(0.0f, 1.0f), 0.2f};
    const float q = uniform(-2.5f, 2.5f), qd = uniform(-12.0f, 12.0f), bus = uniform(6.0f, 16.0f);
    const ServoOutput a = servo_update(cmd, q, qd, lim, motor, bus);
    const ServoOutput b = reference_servo(cmd, q, qd, lim, motor, bus);
    ASSERT_EQ(float_bits_u32(a.duty), float_bits_u32(b.duty)) << i;
    ASSERT_EQ(float_bits_u32(a.voltage_V), float_bits_u32(b.voltage_V)) << i;
    ASSERT_EQ(float_bits_u32(a.tau_cmd_Nm), float_bits_u32(b.tau_cmd_Nm)) << i;
    ASSERT_EQ(a.flags, b.flags) << i;
  }
}

}  // namespace
}  // namespace stride::servo
