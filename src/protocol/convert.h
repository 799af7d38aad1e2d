// Float SI values <-> the fixed-point wire structs, for the firmware (float, as the servo) and, via
// host_convert.hpp, for the host.
//
// Policy (docs/protocol.md, "Fixed point"):
// - round to nearest, ties away from zero;
// - a finite value outside its field's range is clamped to the range and kConvertSaturated is
//   returned (the message is still sent: the servo clamps q_des, tau and duty further anyway);
// - NaN/inf, a negative gain or an unknown mode in a command returns kConvertInvalid and the
//   encode_*_si functions then return 0 and write nothing: a command with a NaN anywhere never
//   becomes a frame, so the firmware keeps its last command until its watchdog stops the motors;
// - telemetry (a measurement, not an actuation) encodes NaN/inf as the field's sentinel
//   (kInvalidI16 / kInvalidU16), which decodes back to NaN.
//
// Freestanding (as src/control/servo): C++11 subset, no std::, no heap, float only.
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

#include "protocol/fixed_point.h"
#include "protocol/frame.h"
#include "protocol/messages.h"

namespace stride {
namespace protocol {

/// One joint's set-point in SI units (the fields of servo::ServoCommand, without its mode).
struct JointSetpointSi {
  float q_des_rad;
  float qd_des_radps;
  float kp_Nm_per_rad;
  float kd_Nms_per_rad;
  float tau_ff_Nm;
};

/// A JointCommand in SI units.
struct JointCommandSi {
  uint8_t mode;  ///< a CommandMode
  JointSetpointSi joint[kNumJoints];
};

/// Telemetry in SI units (NaN where the wire carried a sentinel).
struct TelemetrySi {
  int32_t encoder_counts[kNumJoints];
  float velocity_radps[kNumJoints];
  float duty[kNumJoints];
  float bus_voltage_V;
  uint16_t status;
  uint16_t joint_flags;
  uint16_t last_seq_received;
  uint16_t loop_time_us;
  uint16_t rx_rejected;
};

/// SetZero in SI units.
struct SetZeroSi {
  uint8_t joint_mask;
  float angle_rad[kNumJoints];
};

/// si -> wire; returns ConvertFlag bits. With kConvertInvalid set, out is left unchanged.
inline uint8_t joint_command_from_si(const JointCommandSi& si, JointCommandMsg& out) {
  uint8_t flags = kConvertOk;
  JointCommandMsg m;
  m.mode = si.mode;
  if (si.mode > kCommandActive) flags |= kConvertInvalid;
  for (uint8_t j = 0; j < kNumJoints; ++j) {
    const JointSetpointSi& s = si.joint[j];
    // A negative gain is a sign error upstream, not a value to clamp to 0 (the servo also treats
    // it as invalid input). "!(x >= 0)" also catches NaN, which to_u16 flags anyway.
    if (!(s.kp_Nm_per_rad >= 0.0f) || !(s.kd_Nms_per_rad >= 0.0f)) flags |= kConvertInvalid;
    JointSetpointMsg& w = m.joint[j];
    w.q_des_100urad = to_i16(s.q_des_rad, kAngleScale, flags);
    w.qd_des_mradps = to_i16(s.qd_des_radps, kVelocityScale, flags);
    w.kp_cNm_per_rad = to_u16(s.kp_Nm_per_rad, kKpScale, 0xFFFFu, flags);
    w.kd_mNms_per_rad = to_u16(s.kd_Nms_per_rad, kKdScale, 0xFFFFu, flags);
    w.tau_ff_mNm = to_i16(s.tau_ff_Nm, kTorqueScale, flags);
  }
  if (!(flags & kConvertInvalid)) out = m;
  return flags;
}

/// wire -> si (exact to float rounding: every wire value is representable).
inline void joint_command_to_si(const JointCommandMsg& m, JointCommandSi& out) {
  out.mode = m.mode;
  for (uint8_t j = 0; j < kNumJoints; ++j) {
    const JointSetpointMsg& w = m.joint[j];
    JointSetpointSi& s = out.joint[j];
    s.q_des_rad = from_i16(w.q_des_100urad, kAngleLsb);
    s.qd_des_radps = from_i16(w.qd_des_mradps, kVelocityLsb);
    s.kp_Nm_per_rad = from_u16(w.kp_cNm_per_rad, kKpLsb);
    s.kd_Nms_per_rad = from_u16(w.kd_mNms_per_rad, kKdLsb);
    s.tau_ff_Nm = from_i16(w.tau_ff_mNm, kTorqueLsb);
  }
}

/// Converts and encodes a JointCommand; 0 (nothing written) if any value is invalid (NaN/inf,
/// negative gain, unknown mode) or out is too small. flags (optional) receives the ConvertFlag
/// bits.
inline uint16_t encode_joint_command_si(const JointCommandSi& si, uint16_t seq, uint8_t* out,
                                        uint16_t out_size, uint8_t* flags = nullptr) {
  JointCommandMsg m;
  const uint8_t f = joint_command_from_si(si, m);
  if (flags != nullptr) *flags = f;
  if (f & kConvertInvalid) return 0;
  return encode_joint_command(m, seq, out, out_size);
}

namespace detail {

/// Telemetry field: sentinel for NaN/inf, else rounded and clamped.
inline int16_t telemetry_i16(float value, float scale, uint8_t& flags) {
  if (!finite_f(value)) {
    flags |= kConvertInvalid;
    return kInvalidI16;
  }
  return to_i16(value, scale, flags);
}

inline float telemetry_from_i16(int16_t raw, float lsb) {
  return raw == kInvalidI16 ? nan_f() : from_i16(raw, lsb);
}

}  // namespace detail

/// si -> wire for telemetry; NaN/inf fields become sentinels (flagged kConvertInvalid, but the
/// message is complete and may be sent). Returns ConvertFlag bits.
inline uint8_t telemetry_from_si(const TelemetrySi& si, TelemetryMsg& out) {
  uint8_t flags = kConvertOk;
  for (uint8_t j = 0; j < kNumJoints; ++j) {
    out.encoder_counts[j] = si.encoder_counts[j];
    out.velocity_mradps[j] = detail::telemetry_i16(si.velocity_radps[j], kVelocityScale, flags);
    out.duty_e4[j] = detail::telemetry_i16(si.duty[j], kDutyScale, flags);
  }
  if (finite_f(si.bus_voltage_V)) {
    out.bus_voltage_mV = to_u16(si.bus_voltage_V, kVoltageScale, kInvalidU16 - 1u, flags);
  } else {
    flags |= kConvertInvalid;
    out.bus_voltage_mV = kInvalidU16;
  }
  out.status = si.status;
  out.joint_flags = si.joint_flags;
  out.last_seq_received = si.last_seq_received;
  out.loop_time_us = si.loop_time_us;
  out.rx_rejected = si.rx_rejected;
  return flags;
}

/// wire -> si for telemetry; sentinels become NaN.
inline void telemetry_to_si(const TelemetryMsg& m, TelemetrySi& out) {
  for (uint8_t j = 0; j < kNumJoints; ++j) {
    out.encoder_counts[j] = m.encoder_counts[j];
    out.velocity_radps[j] = detail::telemetry_from_i16(m.velocity_mradps[j], kVelocityLsb);
    out.duty[j] = detail::telemetry_from_i16(m.duty_e4[j], kDutyLsb);
  }
  out.bus_voltage_V =
      m.bus_voltage_mV == kInvalidU16 ? nan_f() : from_u16(m.bus_voltage_mV, kVoltageLsb);
  out.status = m.status;
  out.joint_flags = m.joint_flags;
  out.last_seq_received = m.last_seq_received;
  out.loop_time_us = m.loop_time_us;
  out.rx_rejected = m.rx_rejected;
}

/// si -> wire for SetZero; kConvertInvalid (out unchanged) for NaN/inf or mask bits 4..7.
inline uint8_t set_zero_from_si(const SetZeroSi& si, SetZeroMsg& out) {
  uint8_t flags = kConvertOk;
  SetZeroMsg m;
  m.joint_mask = si.joint_mask;
  if ((si.joint_mask & 0xF0u) != 0) flags |= kConvertInvalid;
  for (uint8_t j = 0; j < kNumJoints; ++j) {
    m.angle_100urad[j] = to_i16(si.angle_rad[j], kAngleScale, flags);
  }
  if (!(flags & kConvertInvalid)) out = m;
  return flags;
}

/// wire -> si for SetZero.
inline void set_zero_to_si(const SetZeroMsg& m, SetZeroSi& out) {
  out.joint_mask = m.joint_mask;
  for (uint8_t j = 0; j < kNumJoints; ++j) {
    out.angle_rad[j] = from_i16(m.angle_100urad[j], kAngleLsb);
  }
}

}  // namespace protocol
}  // namespace stride
