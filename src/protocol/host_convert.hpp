// Host-only glue between stride::JointCommand (core/types.hpp, double SI) and the wire's
// JointCommandMsg. C++20; never included by firmware. The conversion goes through the same
// float functions as the firmware (convert.h), so host and firmware round identically.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "core/types.hpp"
#include "protocol/convert.h"
#include "protocol/frame.h"

namespace stride::protocol {

static_assert(kNumJoints == stride::kNumJoints, "wire and core joint counts differ");
static_assert(static_cast<std::uint8_t>(JointMode::kDisabled) == kCommandDisabled &&
                  static_cast<std::uint8_t>(JointMode::kDamping) == kCommandDamping &&
                  static_cast<std::uint8_t>(JointMode::kActive) == kCommandActive,
              "JointMode and CommandMode must carry the same byte");

namespace detail {

/// double -> float without turning a huge finite double into inf (which the float conversion
/// would call invalid rather than saturated): every wire range is far inside +-1e9.
inline float to_float_clamped(double x) {
  constexpr double kLimit = 1e9;
  if (std::isfinite(x)) x = x > kLimit ? kLimit : (x < -kLimit ? -kLimit : x);
  return static_cast<float>(x);  // NaN and inf stay NaN and inf: convert.h refuses them
}

}  // namespace detail

/// stride::JointCommand -> wire; returns ConvertFlag bits. With kConvertInvalid (NaN/inf anywhere,
/// negative gain, unknown mode) out is left unchanged.
inline std::uint8_t to_wire(const JointCommand& cmd, JointCommandMsg& out) {
  JointCommandSi si{};
  si.mode = static_cast<std::uint8_t>(cmd.mode);
  for (int j = 0; j < stride::kNumJoints; ++j) {
    si.joint[j] = {detail::to_float_clamped(cmd.q_des_rad[j]),
                   detail::to_float_clamped(cmd.qd_des_radps[j]),
                   detail::to_float_clamped(cmd.kp_Nm_per_rad[j]),
                   detail::to_float_clamped(cmd.kd_Nms_per_rad[j]),
                   detail::to_float_clamped(cmd.tau_ff_Nm[j])};
  }
  return joint_command_from_si(si, out);
}

/// wire -> stride::JointCommand (exact: every wire value is a float, and every float a double).
/// An unknown mode byte (the decoder never accepts one) maps to kDisabled.
inline JointCommand from_wire(const JointCommandMsg& msg) {
  JointCommandSi si{};
  joint_command_to_si(msg, si);
  JointCommand cmd;
  cmd.mode = msg.mode <= kCommandActive ? static_cast<JointMode>(msg.mode) : JointMode::kDisabled;
  for (int j = 0; j < stride::kNumJoints; ++j) {
    cmd.q_des_rad[j] = si.joint[j].q_des_rad;
    cmd.qd_des_radps[j] = si.joint[j].qd_des_radps;
    cmd.kp_Nm_per_rad[j] = si.joint[j].kp_Nm_per_rad;
    cmd.kd_Nms_per_rad[j] = si.joint[j].kd_Nms_per_rad;
    cmd.tau_ff_Nm[j] = si.joint[j].tau_ff_Nm;
  }
  return cmd;
}

/// Converts and encodes a JointCommand frame; returns 0 (nothing written) if the command is
/// invalid or out is too small. flags (optional) receives the ConvertFlag bits.
inline std::uint16_t encode_joint_command(const JointCommand& cmd, std::uint16_t seq,
                                          std::uint8_t* out, std::uint16_t out_size,
                                          std::uint8_t* flags = nullptr) {
  JointCommandMsg msg{};
  const std::uint8_t f = to_wire(cmd, msg);
  if (flags != nullptr) *flags = f;
  if (f & kConvertInvalid) return 0;
  return encode_joint_command(msg, seq, out, out_size);
}

/// Firmware state words for messages: "armed configured zeroed" / "FAULT watchdog".
inline std::string describe_status(std::uint16_t st) {
  std::string out;
  auto add = [&](bool on, const char* w) {
    if (!on) return;
    if (!out.empty()) out += ' ';
    out += w;
  };
  add(st & kStatusArmed, "armed");
  add(st & kStatusConfigured, "configured");
  add(st & kStatusZeroed, "zeroed");
  add(st & kStatusFaultLatched, "FAULT");
  add(st & kStatusWatchdog, "watchdog");
  add(st & kStatusInvalidCommand, "invalid-command");
  add(st & kStatusPositionLimit, "position-limit");
  add(st & kStatusBusUndervoltage, "undervoltage");
  add(st & kStatusLoopOverrun, "loop-overrun");
  add(st & kStatusConfigRejected, "config-rejected");
  add(st & kStatusRxOverflow, "rx-overflow");
  return out.empty() ? "disarmed, not configured, not zeroed" : out;
}

}  // namespace stride::protocol
