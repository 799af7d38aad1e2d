#include "protocol/convert.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "control/servo/joint_servo.h"
#include "core/types.hpp"
#include "protocol/host_convert.hpp"
#include "protocol_test_support.hpp"

namespace stride::protocol {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

static_assert(int{kCommandDisabled} == int{servo::kModeDisabled} &&
                  int{kCommandDamping} == int{servo::kModeDamping} &&
                  int{kCommandActive} == int{servo::kModeActive},
              "wire modes must equal the servo's");
static_assert(kNumJoints == stride::kNumJoints);

TEST(FixedPoint, RoundsToNearestTiesAwayFromZero) {
  std::uint8_t f = 0;
  EXPECT_EQ(to_i16(0.00004f, kAngleScale, f), 0);
  EXPECT_EQ(to_i16(0.00006f, kAngleScale, f), 1);
  EXPECT_EQ(to_i16(-0.00006f, kAngleScale, f), -1);
  EXPECT_EQ(to_i16(1.23456f, kAngleScale, f), 12346);
  EXPECT_EQ(to_i16(-1.23454f, kAngleScale, f), -12345);
  // Exact ties (binary fractions): 2.5 and -2.5 units.
  EXPECT_EQ(to_i16(2.5f, 1.0f, f), 3);
  EXPECT_EQ(to_i16(-2.5f, 1.0f, f), -3);
  EXPECT_EQ(to_i16(0.5f, 1.0f, f), 1);
  // The classic x + 0.5 bug: 0.49999997f + 0.5f rounds to 1.0f in float.
  EXPECT_EQ(to_i16(0.49999997f, 1.0f, f), 0);
  EXPECT_EQ(to_i16(-0.49999997f, 1.0f, f), 0);
  EXPECT_EQ(to_u16(0.49999997f, 1.0f, 100, f), 0);
  EXPECT_EQ(f, kConvertOk);
}

TEST(FixedPoint, SaturatesFiniteOutOfRangeValuesWithAFlag) {
  std::uint8_t f = 0;
  EXPECT_EQ(to_i16(3.27674f, kAngleScale, f), 32767);  // rounds into range: no flag
  EXPECT_EQ(f, kConvertOk);
  EXPECT_EQ(to_i16(3.2768f, kAngleScale, f), 32767);
  EXPECT_EQ(f, kConvertSaturated);
  f = 0;
  EXPECT_EQ(to_i16(-4.0f, kAngleScale, f), -32767);  // symmetric: -32768 is telemetry's NaN
  EXPECT_EQ(f, kConvertSaturated);
  f = 0;
  EXPECT_EQ(to_i16(3.0e38f, kAngleScale, f), 32767);  // product overflows float: still a clamp
  EXPECT_EQ(f, kConvertSaturated);
  f = 0;
  EXPECT_EQ(to_u16(-0.001f, kKpScale, 0xFFFF, f), 0);  // rounds to 0: in range
  EXPECT_EQ(f, kConvertOk);
  EXPECT_EQ(to_u16(-0.01f, kKpScale, 0xFFFF, f), 0);
  EXPECT_EQ(f, kConvertSaturated);
  f = 0;
  EXPECT_EQ(to_u16(1000.0f, kKpScale, 0xFFFF, f), 0xFFFF);
  EXPECT_EQ(f, kConvertSaturated);
}

TEST(FixedPoint, NanAndInfAreInvalid) {
  for (float x : {kNaN, kInf, -kInf}) {
    std::uint8_t f = 0;
    EXPECT_EQ(to_i16(x, kAngleScale, f), 0);
    EXPECT_EQ(f, kConvertInvalid);
    f = 0;
    EXPECT_EQ(to_u16(x, kKpScale, 0xFFFF, f), 0);
    EXPECT_EQ(f, kConvertInvalid);
  }
  EXPECT_FALSE(finite_f(nan_f()));
  EXPECT_TRUE(std::isnan(nan_f()));
}

// Every raw value survives raw -> float -> raw for every scale the wire uses.
TEST(FixedPoint, EveryRawValueRoundTripsExactly) {
  const float scales[] = {kAngleScale,  kVelocityScale, kKpScale,     kKdScale,
                          kTorqueScale, kDutyScale,     kVoltageScale};
  const float lsbs[] = {kAngleLsb, kVelocityLsb, kKpLsb, kKdLsb, kTorqueLsb, kDutyLsb, kVoltageLsb};
  for (int s = 0; s < 7; ++s) {
    EXPECT_FLOAT_EQ(scales[s] * lsbs[s], 1.0f);
    for (int raw = -32767; raw <= 32767; ++raw) {
      std::uint8_t f = 0;
      const auto r = static_cast<std::int16_t>(raw);
      ASSERT_EQ(to_i16(from_i16(r, lsbs[s]), scales[s], f), r) << s;
      ASSERT_EQ(f, kConvertOk);
    }
    for (int raw = 0; raw <= 0xFFFF; ++raw) {
      std::uint8_t f = 0;
      const auto r = static_cast<std::uint16_t>(raw);
      ASSERT_EQ(to_u16(from_u16(r, lsbs[s]), scales[s], 0xFFFF, f), r) << s;
    }
  }
}

JointCommandSi sample_si() {
  JointCommandSi si{};
  si.mode = kCommandActive;
  for (int j = 0; j < kNumJoints; ++j) {
    si.joint[j] = {0.3f * static_cast<float>(j) - 0.5f, -2.0f + static_cast<float>(j), 40.0f, 1.25f,
                   -0.75f * static_cast<float>(j)};
  }
  return si;
}

TEST(Convert, JointCommandSiRoundTripWithinResolution) {
  const JointCommandSi si = sample_si();
  JointCommandMsg m{};
  EXPECT_EQ(joint_command_from_si(si, m), kConvertOk);
  JointCommandSi back{};
  joint_command_to_si(m, back);
  EXPECT_EQ(back.mode, si.mode);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_NEAR(back.joint[j].q_des_rad, si.joint[j].q_des_rad, 0.5e-4 + 1e-7);
    EXPECT_NEAR(back.joint[j].qd_des_radps, si.joint[j].qd_des_radps, 0.5e-3 + 1e-6);
    EXPECT_NEAR(back.joint[j].kp_Nm_per_rad, si.joint[j].kp_Nm_per_rad, 0.5e-2 + 1e-5);
    EXPECT_NEAR(back.joint[j].kd_Nms_per_rad, si.joint[j].kd_Nms_per_rad, 0.5e-3 + 1e-6);
    EXPECT_NEAR(back.joint[j].tau_ff_Nm, si.joint[j].tau_ff_Nm, 0.5e-3 + 1e-6);
  }
}

// A NaN (or inf, or negative gain, or unknown mode) anywhere in a command never becomes a frame.
TEST(Convert, InvalidCommandsNeverEncode) {
  std::uint8_t out[kMaxFrameBytes];
  for (int j = 0; j < kNumJoints; ++j) {
    for (int field = 0; field < 5; ++field) {
      for (float bad : {kNaN, kInf, -kInf}) {
        JointCommandSi si = sample_si();
        JointSetpointSi& s = si.joint[j];
        float* const fields[] = {&s.q_des_rad, &s.qd_des_radps, &s.kp_Nm_per_rad, &s.kd_Nms_per_rad,
                                 &s.tau_ff_Nm};
        *fields[field] = bad;
        std::uint8_t flags = 0;
        std::fill(std::begin(out), std::end(out), 0xAA);
        EXPECT_EQ(encode_joint_command_si(si, 1, out, sizeof out, &flags), 0);
        EXPECT_TRUE(flags & kConvertInvalid);
        EXPECT_EQ(out[0], 0xAA) << "nothing may be written";
        JointCommandMsg m = test::joint_command_extreme(0, false).body.joint_command;
        const JointCommandMsg before = m;
        EXPECT_TRUE(joint_command_from_si(si, m) & kConvertInvalid);
        EXPECT_EQ(m.joint[j].q_des_100urad, before.joint[j].q_des_100urad) << "out untouched";
      }
    }
  }
  JointCommandSi neg = sample_si();
  neg.joint[2].kp_Nm_per_rad = -1.0f;
  EXPECT_EQ(encode_joint_command_si(neg, 1, out, sizeof out), 0);
  neg = sample_si();
  neg.joint[0].kd_Nms_per_rad = -0.0001f;
  EXPECT_EQ(encode_joint_command_si(neg, 1, out, sizeof out), 0);
  JointCommandSi mode = sample_si();
  mode.mode = 3;
  EXPECT_EQ(encode_joint_command_si(mode, 1, out, sizeof out), 0);
  // A valid one encodes, and a clamped one encodes with the flag.
  EXPECT_EQ(encode_joint_command_si(sample_si(), 1, out, sizeof out), 50);
  JointCommandSi big = sample_si();
  big.joint[1].tau_ff_Nm = 100.0f;
  std::uint8_t flags = 0;
  EXPECT_EQ(encode_joint_command_si(big, 1, out, sizeof out, &flags), 50);
  EXPECT_EQ(flags, kConvertSaturated);
}

TEST(Convert, TelemetryNanBecomesTheSentinelAndBackToNan) {
  TelemetrySi si{};
  for (int j = 0; j < kNumJoints; ++j) {
    si.encoder_counts[j] = -1000000 * j;
    si.velocity_radps[j] = 1.5f * static_cast<float>(j) - 2.0f;
    si.duty[j] = 0.25f * static_cast<float>(j) - 0.4f;
  }
  si.velocity_radps[2] = kNaN;
  si.duty[3] = -kInf;
  si.bus_voltage_V = 12.345f;
  si.status = kStatusArmed | kStatusConfigured;
  si.joint_flags = 0x8421;
  si.last_seq_received = 65535;
  si.loop_time_us = 612;
  si.rx_rejected = 7;
  TelemetryMsg m{};
  EXPECT_EQ(telemetry_from_si(si, m), kConvertInvalid);
  EXPECT_EQ(m.velocity_mradps[2], kInvalidI16);
  EXPECT_EQ(m.duty_e4[3], kInvalidI16);
  EXPECT_EQ(m.bus_voltage_mV, 12345);

  Decoder d{};
  ASSERT_EQ(test::feed(d, test::frame_of([&] {
                         Message msg{};
                         msg.type = kMsgTelemetry;
                         msg.body.telemetry = m;
                         return msg;
                       }()))
                .size(),
            1u);
  TelemetrySi back{};
  telemetry_to_si(d.msg.body.telemetry, back);
  EXPECT_TRUE(std::isnan(back.velocity_radps[2]));
  EXPECT_TRUE(std::isnan(back.duty[3]));
  EXPECT_NEAR(back.velocity_radps[1], -0.5f, 1e-6f);
  EXPECT_NEAR(back.duty[0], -0.4f, 1e-6f);
  EXPECT_NEAR(back.bus_voltage_V, 12.345f, 1e-5f);
  EXPECT_EQ(back.encoder_counts[3], -3000000);
  EXPECT_EQ(back.joint_flags, 0x8421);
  EXPECT_EQ(back.last_seq_received, 65535);
  EXPECT_EQ(back.loop_time_us, 612);
  EXPECT_EQ(back.rx_rejected, 7);

  si.bus_voltage_V = kNaN;
  EXPECT_TRUE(telemetry_from_si(si, m) & kConvertInvalid);
  EXPECT_EQ(m.bus_voltage_mV, kInvalidU16);
  si.bus_voltage_V = 70.0f;  // above 65.534 V
  si.velocity_radps[2] = 0.0f;
  si.duty[3] = 0.0f;
  EXPECT_EQ(telemetry_from_si(si, m), kConvertSaturated);
  EXPECT_EQ(m.bus_voltage_mV, 65534);
  telemetry_to_si(m, back);
  EXPECT_FALSE(std::isnan(back.bus_voltage_V));
}

TEST(Convert, SetZeroRoundTripAndRefusals) {
  SetZeroSi si{0x05, {0.1f, -1.5708f, 0.0f, 3.2767f}};
  SetZeroMsg m{};
  EXPECT_EQ(set_zero_from_si(si, m), kConvertOk);
  SetZeroSi back{};
  set_zero_to_si(m, back);
  EXPECT_EQ(back.joint_mask, 0x05);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_NEAR(back.angle_rad[j], si.angle_rad[j], 0.5e-4f);
  si.angle_rad[2] = kNaN;
  EXPECT_TRUE(set_zero_from_si(si, m) & kConvertInvalid);
  si.angle_rad[2] = 0.0f;
  si.joint_mask = 0x10;
  EXPECT_TRUE(set_zero_from_si(si, m) & kConvertInvalid);
}

// ---- host_convert.hpp: stride::JointCommand <-> wire -------------------------------------------

TEST(HostConvert, JointCommandRoundTripWithinResolution) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> q(-3.2, 3.2), qd(-30.0, 30.0), kp(0.0, 650.0),
      kd(0.0, 65.0), tau(-32.0, 32.0);
  for (int trial = 0; trial < 1000; ++trial) {
    JointCommand cmd;
    cmd.mode = static_cast<JointMode>(trial % 3);
    for (int j = 0; j < stride::kNumJoints; ++j) {
      cmd.q_des_rad[j] = q(rng);
      cmd.qd_des_radps[j] = qd(rng);
      cmd.kp_Nm_per_rad[j] = kp(rng);
      cmd.kd_Nms_per_rad[j] = kd(rng);
      cmd.tau_ff_Nm[j] = tau(rng);
    }
    std::uint8_t frame[kMaxFrameBytes];
    std::uint8_t flags = 0xFF;
    const std::uint16_t n =
        encode_joint_command(cmd, static_cast<std::uint16_t>(trial), frame, sizeof frame, &flags);
    ASSERT_EQ(n, 50);
    ASSERT_EQ(flags, kConvertOk);
    Decoder d{};
    for (std::uint16_t i = 0; i < n; ++i) decoder_push(d, frame[i]);
    ASSERT_EQ(d.stats.accepted, 1u);
    const JointCommand back = from_wire(*as_joint_command(d.msg));
    EXPECT_EQ(back.mode, cmd.mode);
    // Half an LSB plus the float rounding of the value itself (relative 6e-8).
    for (int j = 0; j < stride::kNumJoints; ++j) {
      EXPECT_NEAR(back.q_des_rad[j], cmd.q_des_rad[j], 0.5e-4 + 1e-6);
      EXPECT_NEAR(back.qd_des_radps[j], cmd.qd_des_radps[j], 0.5e-3 + 1e-5);
      EXPECT_NEAR(back.kp_Nm_per_rad[j], cmd.kp_Nm_per_rad[j], 0.5e-2 + 1e-4);
      EXPECT_NEAR(back.kd_Nms_per_rad[j], cmd.kd_Nms_per_rad[j], 0.5e-3 + 1e-5);
      EXPECT_NEAR(back.tau_ff_Nm[j], cmd.tau_ff_Nm[j], 0.5e-3 + 1e-5);
    }
  }
}

TEST(HostConvert, NanInfNegativeGainAndUnknownModeRefuse) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::uint8_t frame[kMaxFrameBytes];
  JointCommand cmd;  // disabled, all zeros: valid
  EXPECT_EQ(encode_joint_command(cmd, 0, frame, sizeof frame), 50);
  // Even a disabled/damping command with NaN in a field it ignores is refused: simplest rule.
  cmd.q_des_rad[1] = nan;
  EXPECT_EQ(encode_joint_command(cmd, 0, frame, sizeof frame), 0);
  cmd = JointCommand{};
  cmd.tau_ff_Nm[3] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(encode_joint_command(cmd, 0, frame, sizeof frame), 0);
  cmd = JointCommand{};
  cmd.kd_Nms_per_rad[0] = -1.0;
  EXPECT_EQ(encode_joint_command(cmd, 0, frame, sizeof frame), 0);
  cmd = JointCommand{};
  cmd.mode = static_cast<JointMode>(7);
  EXPECT_EQ(encode_joint_command(cmd, 0, frame, sizeof frame), 0);
  // Huge finite values clamp (and say so) instead of being called invalid.
  cmd = JointCommand{};
  cmd.q_des_rad[0] = 1e300;
  cmd.kp_Nm_per_rad[2] = 1e12;
  JointCommandMsg m{};
  EXPECT_EQ(to_wire(cmd, m), kConvertSaturated);
  EXPECT_EQ(m.joint[0].q_des_100urad, 32767);
  EXPECT_EQ(m.joint[2].kp_cNm_per_rad, 0xFFFF);
  EXPECT_NEAR(from_wire(m).q_des_rad[0], 3.2767, 1e-6);
}

}  // namespace
}  // namespace stride::protocol
