// The Pi <-> Arduino messages: wire structs in fixed point (raw integers, units in the field
// names), their fixed payload sizes, and little-endian (de)serialisation. docs/protocol.md has the
// frame layout, every field's resolution and range, and the byte budget of a 1 kHz cycle.
//
// The structs are never memcpy'd to the wire: padding and alignment differ between AVR and the
// host, so every field is written byte by byte, little-endian, in declaration order.
//
// Freestanding (as src/control/servo): C++11 subset, no std::, no heap, no exceptions.
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

#include "protocol/fixed_point.h"

namespace stride {
namespace protocol {

/// Bumped whenever the layout or meaning of an existing message changes. New message types may be
/// added without a bump: an old decoder rejects them as bad_type, which it counts.
const uint8_t kProtocolVersion = 1;

/// Joints on the wire, in the order right_hip, right_knee, left_hip, left_knee
/// (stride::JointIndex).
const uint8_t kNumJoints = 4;

/// Message types. Bit 7 set = firmware -> host. The decoder accepts every known type in either
/// direction (host and firmware share it); each side ignores types that are not meant for it.
enum MsgType : uint8_t {
  kMsgJointCommand = 0x01,  ///< host -> firmware, every control cycle
  kMsgSetZero = 0x02,       ///< host -> firmware: encoder offsets
  kMsgConfig = 0x03,        ///< host -> firmware: watchdog, limits, motor, estimator
  kMsgArm = 0x04,           ///< host -> firmware: leave the disarmed state / clear latched faults
  kMsgDisarm = 0x05,        ///< host -> firmware: motors off
  kMsgHeartbeat = 0x06,     ///< either direction: keeps the link alive, no actuation
  kMsgTelemetry = 0x81,     ///< firmware -> host, every firmware cycle
  // Disturbance rig (firmware/disturbance, Arduino Uno): two DShot propellers on the boom.
  kMsgPropellerCommand = 0x07,    ///< host -> propeller firmware: thrust per propeller
  kMsgPropellerConfig = 0x08,     ///< host -> propeller firmware: thrust curve, ramp, failsafe
  kMsgPropellerTelemetry = 0x82,  ///< propeller firmware -> host
};

/// Values of JointCommandMsg::mode. Equal to stride::servo::ServoMode and stride::JointMode (not
/// included here: protocol depends on nothing); protocol_test checks that they agree.
enum CommandMode : uint8_t {
  kCommandDisabled = 0,  ///< H-bridge off
  kCommandDamping = 1,   ///< tau = -kd qd
  kCommandActive = 2,    ///< tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff
};

/// Bits of TelemetryMsg::status (bits 11..15 reserved: sent as 0, ignored by the host).
enum StatusFlag : uint16_t {
  kStatusArmed = 1u << 0,            ///< motors may be driven (armed and no latched fault)
  kStatusConfigured = 1u << 1,       ///< a valid Config has been applied since reset
  kStatusZeroed = 1u << 2,           ///< SetZero applied to every joint since reset
  kStatusFaultLatched = 1u << 3,     ///< a fault disarmed the motors; cleared only by Arm
  kStatusWatchdog = 1u << 4,         ///< the command watchdog expired (latches a fault)
  kStatusInvalidCommand = 1u << 5,   ///< the servo flagged invalid input (latches a fault)
  kStatusPositionLimit = 1u << 6,    ///< a joint is past its limit + margin
  kStatusBusUndervoltage = 1u << 7,  ///< bus voltage below what the firmware can drive with
  kStatusLoopOverrun = 1u << 8,      ///< the last firmware cycle overran its period
  kStatusConfigRejected = 1u << 9,   ///< the last Config failed the firmware's range checks
  kStatusRxOverflow = 1u << 10,      ///< the UART receive buffer overflowed since last telemetry
};

// ---- Fixed-point resolutions: scale = units per SI unit, lsb = 1 / scale -----------------------

const float kAngleScale = 1e4f;  ///< angles: 1e-4 rad per unit, int16 -> +-3.2767 rad
const float kAngleLsb = 1e-4f;
const float kVelocityScale = 1e3f;  ///< velocities: 1e-3 rad/s per unit -> +-32.767 rad/s
const float kVelocityLsb = 1e-3f;
const float kKpScale = 1e2f;  ///< kp: 0.01 N m/rad per unit, uint16 -> 0..655.35 N m/rad
const float kKpLsb = 1e-2f;
const float kKdScale = 1e3f;  ///< kd: 0.001 N m s/rad per unit, uint16 -> 0..65.535 N m s/rad
const float kKdLsb = 1e-3f;
const float kTorqueScale = 1e3f;  ///< torques: 1e-3 N m per unit, int16 -> +-32.767 N m
const float kTorqueLsb = 1e-3f;
const float kDutyScale = 1e4f;  ///< duty: 1e-4 per unit, int16 -> +-3.2767 (|duty| <= 1 used)
const float kDutyLsb = 1e-4f;
const float kVoltageScale = 1e3f;  ///< bus voltage: 1 mV per unit, uint16 -> 0..65.534 V
const float kVoltageLsb = 1e-3f;

/// Telemetry sentinel of a signed field whose firmware value was NaN/inf.
const int16_t kInvalidI16 = -32768;
/// Telemetry sentinel of an unsigned field whose firmware value was NaN/inf.
const uint16_t kInvalidU16 = 0xFFFFu;

// ---- Wire structs ------------------------------------------------------------------------------

/// One joint's set-point, fixed point.
struct JointSetpointMsg {
  int16_t q_des_100urad;     ///< desired angle, 1e-4 rad
  int16_t qd_des_mradps;     ///< desired velocity, 1e-3 rad/s
  uint16_t kp_cNm_per_rad;   ///< position gain, 0.01 N m/rad
  uint16_t kd_mNms_per_rad;  ///< velocity gain, 0.001 N m s/rad
  int16_t tau_ff_mNm;        ///< feed-forward torque, 0.001 N m
};

/// kMsgJointCommand: one mode for all joints, then the four set-points (joint order).
struct JointCommandMsg {
  uint8_t mode;  ///< a CommandMode; any other value is rejected (bad_value)
  JointSetpointMsg joint[kNumJoints];
};

/// kMsgTelemetry: what the firmware measured and did in its last cycle.
struct TelemetryMsg {
  int32_t encoder_counts[kNumJoints];   ///< raw 4x quadrature counts, before the SetZero offset
  int16_t velocity_mradps[kNumJoints];  ///< firmware velocity estimate, 1e-3 rad/s; -32768 = NaN
  int16_t duty_e4[kNumJoints];          ///< applied signed H-bridge duty, 1e-4; -32768 = NaN
  uint16_t bus_voltage_mV;              ///< 1 mV; 0xFFFF = not measured / NaN
  uint16_t status;                      ///< StatusFlag bits
  uint16_t joint_flags;                 ///< joint j's servo::ServoFlag bits at bits 4j..4j+3
  uint16_t last_seq_received;           ///< seq of the last frame the firmware accepted
  uint16_t loop_time_us;                ///< duration of the last firmware cycle (saturates)
  uint16_t rx_rejected;                 ///< frames the firmware rejected since reset (mod 2^16)
};

/// kMsgSetZero: for each joint in joint_mask, offset its encoder so the current counts read
/// angle_100urad.
struct SetZeroMsg {
  uint8_t joint_mask;                 ///< bit j = joint j; bits 4..7 must be 0
  int16_t angle_100urad[kNumJoints];  ///< angle the current position shall read, 1e-4 rad
};

/// Motor constants (as stride::servo::MotorParams, same field order), IEEE-754 binary32.
struct MotorParamsMsg {
  float resistance_ohm;
  float torque_constant_Nm_per_A;
  float back_emf_constant_Vs_per_rad;
  float gear_ratio;
  float voltage_limit_V;
};

/// One joint's safety envelope (as stride::servo::JointLimits, same field order), binary32.
struct JointLimitsMsg {
  float q_min_rad;
  float q_max_rad;
  float tau_max_Nm;
  float duty_max;
  float limit_margin_rad;
};

/// kMsgConfig: everything the firmware needs from config/ (so no tunable number is compiled into
/// the firmware). Physical constants are binary32, not fixed point: they span orders of magnitude,
/// need relative precision, and the message is sent once per connection, not every cycle. The
/// decoder rejects NaN/inf and a zero watchdog; range checks are the firmware's (servo validators).
struct ConfigMsg {
  uint16_t watchdog_timeout_ms;     ///< no valid JointCommand for this long -> motors off; >= 1
  uint8_t velocity_window_samples;  ///< servo::VelocityEstimatorParams::window_samples
  uint8_t encoder_invert_mask;      ///< bit j: negate joint j's counts (bits 4..7 must be 0)
  uint8_t motor_invert_mask;        ///< bit j: negate joint j's duty (bits 4..7 must be 0)
  float velocity_cutoff_hz;         ///< servo::VelocityEstimatorParams::cutoff_hz
  float encoder_counts_per_rev;     ///< servo::EncoderConfig::counts_per_rev (output shaft)
  MotorParamsMsg motor;             ///< the same for all four gearmotors
  JointLimitsMsg joint[kNumJoints];
};

/// Propellers of the disturbance rig (0 = horizontal, 1 = vertical, as config/rig/default.yaml).
const uint8_t kNumPropellers = 2;
/// Points of the propeller thrust curve (DShot throttle -> thrust, piecewise linear).
const uint8_t kThrustCurveMaxPoints = 8;

/// kMsgPropellerCommand: wanted thrust per propeller.
struct PropellerCommandMsg {
  int16_t thrust_mN[kNumPropellers];  ///< 1e-3 N, >= 0 used (negative = 0: the ESCs do not reverse)
};

/// kMsgPropellerConfig: the thrust curve (config/rig/default.yaml thrust_curve, in N) and limits.
struct PropellerConfigMsg {
  uint8_t points;                            ///< used curve points, 2 .. kThrustCurveMaxPoints
  uint16_t throttle[kThrustCurveMaxPoints];  ///< DShot throttle, 48 .. 2047, increasing
  float thrust_N[kThrustCurveMaxPoints];     ///< thrust at each (N), non-decreasing, finite
  float ramp_N_per_s;                        ///< |d thrust / dt| limit of the command (N/s), > 0
  uint16_t failsafe_ms;  ///< no valid PropellerCommand for this long -> thrust 0; 1 .. 100
};

/// kMsgPropellerTelemetry: what the propeller firmware sends.
struct PropellerTelemetryMsg {
  uint16_t throttle[kNumPropellers];  ///< DShot throttle value last sent (0 = motor stop)
  int16_t thrust_mN[kNumPropellers];  ///< thrust after the ramp limit, 1e-3 N
  uint16_t status;                    ///< PropellerStatus bits
  uint16_t last_seq_received;         ///< seq of the last frame accepted
  uint16_t rx_rejected;               ///< frames rejected since reset (mod 2^16)
  uint16_t dshot_frames;              ///< DShot frames sent since reset (mod 2^16)
  uint16_t loop_time_us;              ///< duration of the last cycle, DShot frame included
};

/// Bits of PropellerTelemetryMsg::status.
enum PropellerStatus : uint16_t {
  kPropArmed = 1u << 0,           ///< thrust commands are applied
  kPropConfigured = 1u << 1,      ///< a valid PropellerConfig was applied since reset
  kPropFailsafe = 1u << 2,        ///< no command for failsafe_ms: thrust 0, latched until Arm
  kPropConfigRejected = 1u << 3,  ///< the last PropellerConfig failed the range checks
  kPropRxOverflow = 1u << 4,      ///< UART data overrun or ring full since the last telemetry
};

// ---- Sizes -------------------------------------------------------------------------------------

/// Header: version u8, type u8, seq u16, payload length u8.
const uint8_t kHeaderBytes = 5;
const uint8_t kCrcBytes = 2;
const uint8_t kJointCommandPayloadBytes = 1 + kNumJoints * 10;                             // 41
const uint8_t kTelemetryPayloadBytes = kNumJoints * (4 + 2 + 2) + 6 * 2;                   // 44
const uint8_t kSetZeroPayloadBytes = 1 + kNumJoints * 2;                                   // 9
const uint8_t kConfigPayloadBytes = 2 + 3 + 2 * 4 + 5 * 4 + kNumJoints * 5 * 4;            // 113
const uint8_t kPropellerCommandPayloadBytes = kNumPropellers * 2;                          // 4
const uint8_t kPropellerConfigPayloadBytes = 1 + kThrustCurveMaxPoints * (2 + 4) + 4 + 2;  // 55
const uint8_t kPropellerTelemetryPayloadBytes = kNumPropellers * 4 + 5 * 2;                // 18
const uint8_t kMaxPayloadBytes = kConfigPayloadBytes;
/// Largest decoded frame (header + payload + CRC): the decoder's buffer.
const uint8_t kMaxRawBytes = kHeaderBytes + kMaxPayloadBytes + kCrcBytes;  // 120
/// Bytes of a frame beyond its payload: header, CRC, one COBS code byte (COBS adds one per started
/// 254-byte block, and raw frames are shorter) and the 0x00 delimiter.
const uint8_t kFrameOverheadBytes = kHeaderBytes + kCrcBytes + 1 + 1;   // 9
const uint8_t kMaxFrameBytes = kMaxPayloadBytes + kFrameOverheadBytes;  // 122
static_assert(kMaxRawBytes <= 253, "raw frames must fit one COBS block (no 0xFF codes)");

/// Payload size of a message type, or -1 if the type is unknown.
inline int16_t payload_size(uint8_t type) {
  switch (type) {
    case kMsgJointCommand:
      return kJointCommandPayloadBytes;
    case kMsgTelemetry:
      return kTelemetryPayloadBytes;
    case kMsgSetZero:
      return kSetZeroPayloadBytes;
    case kMsgConfig:
      return kConfigPayloadBytes;
    case kMsgPropellerCommand:
      return kPropellerCommandPayloadBytes;
    case kMsgPropellerConfig:
      return kPropellerConfigPayloadBytes;
    case kMsgPropellerTelemetry:
      return kPropellerTelemetryPayloadBytes;
    case kMsgArm:
    case kMsgDisarm:
    case kMsgHeartbeat:
      return 0;
    default:
      return -1;
  }
}

/// Encoded size on the wire (COBS code byte and delimiter included) of a message type, 0 if the
/// type is unknown.
inline uint8_t frame_size(uint8_t type) {
  const int16_t n = payload_size(type);
  return n < 0 ? 0 : static_cast<uint8_t>(n + kFrameOverheadBytes);
}

/// A decoded message: its type and sequence number, and the payload of that type (Arm, Disarm and
/// Heartbeat have none).
struct Message {
  uint8_t type;  ///< a MsgType
  uint16_t seq;  ///< sender's sequence number
  union {
    JointCommandMsg joint_command;
    TelemetryMsg telemetry;
    SetZeroMsg set_zero;
    ConfigMsg config;
    PropellerCommandMsg propeller_command;
    PropellerConfigMsg propeller_config;
    PropellerTelemetryMsg propeller_telemetry;
  } body;
};

/// The payload if msg is of that type, else null (the accessors of the tagged union).
inline const JointCommandMsg* as_joint_command(const Message& msg) {
  return msg.type == kMsgJointCommand ? &msg.body.joint_command : nullptr;
}
inline const TelemetryMsg* as_telemetry(const Message& msg) {
  return msg.type == kMsgTelemetry ? &msg.body.telemetry : nullptr;
}
inline const SetZeroMsg* as_set_zero(const Message& msg) {
  return msg.type == kMsgSetZero ? &msg.body.set_zero : nullptr;
}
inline const ConfigMsg* as_config(const Message& msg) {
  return msg.type == kMsgConfig ? &msg.body.config : nullptr;
}
inline const PropellerCommandMsg* as_propeller_command(const Message& msg) {
  return msg.type == kMsgPropellerCommand ? &msg.body.propeller_command : nullptr;
}
inline const PropellerConfigMsg* as_propeller_config(const Message& msg) {
  return msg.type == kMsgPropellerConfig ? &msg.body.propeller_config : nullptr;
}
inline const PropellerTelemetryMsg* as_propeller_telemetry(const Message& msg) {
  return msg.type == kMsgPropellerTelemetry ? &msg.body.propeller_telemetry : nullptr;
}

// ---- Serialisation -----------------------------------------------------------------------------

namespace detail {

/// Little-endian writer over a buffer the caller has sized (payload_size bytes).
struct Writer {
  uint8_t* p;
};
inline void put_u8(Writer& w, uint8_t v) { *w.p++ = v; }
inline void put_u16(Writer& w, uint16_t v) {
  *w.p++ = static_cast<uint8_t>(v & 0xFFu);
  *w.p++ = static_cast<uint8_t>(v >> 8);
}
inline void put_i16(Writer& w, int16_t v) { put_u16(w, static_cast<uint16_t>(v)); }
inline void put_u32(Writer& w, uint32_t v) {
  put_u16(w, static_cast<uint16_t>(v & 0xFFFFu));
  put_u16(w, static_cast<uint16_t>(v >> 16));
}
inline void put_i32(Writer& w, int32_t v) { put_u32(w, static_cast<uint32_t>(v)); }
inline void put_f32(Writer& w, float v) { put_u32(w, float_bits(v)); }

/// Little-endian reader over a payload whose size the decoder has checked.
struct Reader {
  const uint8_t* p;
};
inline uint8_t get_u8(Reader& r) { return *r.p++; }
inline uint16_t get_u16(Reader& r) {
  const uint16_t lo = *r.p++;
  const uint16_t hi = *r.p++;
  return static_cast<uint16_t>(lo | (hi << 8));
}
// Two's complement reinterpretation; implementation-defined before C++20 but what gcc, clang and
// avr-gcc all do.
inline int16_t get_i16(Reader& r) { return static_cast<int16_t>(get_u16(r)); }
inline uint32_t get_u32(Reader& r) {
  const uint32_t lo = get_u16(r);
  const uint32_t hi = get_u16(r);
  return lo | (hi << 16);
}
inline int32_t get_i32(Reader& r) { return static_cast<int32_t>(get_u32(r)); }
inline float get_f32(Reader& r) { return float_from_bits(get_u32(r)); }

inline void write_payload(const JointCommandMsg& m, Writer& w) {
  put_u8(w, m.mode);
  for (uint8_t j = 0; j < kNumJoints; ++j) {
    put_i16(w, m.joint[j].q_des_100urad);
    put_i16(w, m.joint[j].qd_des_mradps);
    put_u16(w, m.joint[j].kp_cNm_per_rad);
    put_u16(w, m.joint[j].kd_mNms_per_rad);
    put_i16(w, m.joint[j].tau_ff_mNm);
  }
}

inline void read_payload(Reader& r, JointCommandMsg& m) {
  m.mode = get_u8(r);
  for (uint8_t j = 0; j < kNumJoints; ++j) {
    m.joint[j].q_des_100urad = get_i16(r);
    m.joint[j].qd_des_mradps = get_i16(r);
    m.joint[j].kp_cNm_per_rad = get_u16(r);
    m.joint[j].kd_mNms_per_rad = get_u16(r);
    m.joint[j].tau_ff_mNm = get_i16(r);
  }
}

inline void write_payload(const TelemetryMsg& m, Writer& w) {
  for (uint8_t j = 0; j < kNumJoints; ++j) put_i32(w, m.encoder_counts[j]);
  for (uint8_t j = 0; j < kNumJoints; ++j) put_i16(w, m.velocity_mradps[j]);
  for (uint8_t j = 0; j < kNumJoints; ++j) put_i16(w, m.duty_e4[j]);
  put_u16(w, m.bus_voltage_mV);
  put_u16(w, m.status);
  put_u16(w, m.joint_flags);
  put_u16(w, m.last_seq_received);
  put_u16(w, m.loop_time_us);
  put_u16(w, m.rx_rejected);
}

inline void read_payload(Reader& r, TelemetryMsg& m) {
  for (uint8_t j = 0; j < kNumJoints; ++j) m.encoder_counts[j] = get_i32(r);
  for (uint8_t j = 0; j < kNumJoints; ++j) m.velocity_mradps[j] = get_i16(r);
  for (uint8_t j = 0; j < kNumJoints; ++j) m.duty_e4[j] = get_i16(r);
  m.bus_voltage_mV = get_u16(r);
  m.status = get_u16(r);
  m.joint_flags = get_u16(r);
  m.last_seq_received = get_u16(r);
  m.loop_time_us = get_u16(r);
  m.rx_rejected = get_u16(r);
}

inline void write_payload(const SetZeroMsg& m, Writer& w) {
  put_u8(w, m.joint_mask);
  for (uint8_t j = 0; j < kNumJoints; ++j) put_i16(w, m.angle_100urad[j]);
}

inline void read_payload(Reader& r, SetZeroMsg& m) {
  m.joint_mask = get_u8(r);
  for (uint8_t j = 0; j < kNumJoints; ++j) m.angle_100urad[j] = get_i16(r);
}

inline void write_payload(const ConfigMsg& m, Writer& w) {
  put_u16(w, m.watchdog_timeout_ms);
  put_u8(w, m.velocity_window_samples);
  put_u8(w, m.encoder_invert_mask);
  put_u8(w, m.motor_invert_mask);
  put_f32(w, m.velocity_cutoff_hz);
  put_f32(w, m.encoder_counts_per_rev);
  put_f32(w, m.motor.resistance_ohm);
  put_f32(w, m.motor.torque_constant_Nm_per_A);
  put_f32(w, m.motor.back_emf_constant_Vs_per_rad);
  put_f32(w, m.motor.gear_ratio);
  put_f32(w, m.motor.voltage_limit_V);
  for (uint8_t j = 0; j < kNumJoints; ++j) {
    put_f32(w, m.joint[j].q_min_rad);
    put_f32(w, m.joint[j].q_max_rad);
    put_f32(w, m.joint[j].tau_max_Nm);
    put_f32(w, m.joint[j].duty_max);
    put_f32(w, m.joint[j].limit_margin_rad);
  }
}

inline void read_payload(Reader& r, ConfigMsg& m) {
  m.watchdog_timeout_ms = get_u16(r);
  m.velocity_window_samples = get_u8(r);
  m.encoder_invert_mask = get_u8(r);
  m.motor_invert_mask = get_u8(r);
  m.velocity_cutoff_hz = get_f32(r);
  m.encoder_counts_per_rev = get_f32(r);
  m.motor.resistance_ohm = get_f32(r);
  m.motor.torque_constant_Nm_per_A = get_f32(r);
  m.motor.back_emf_constant_Vs_per_rad = get_f32(r);
  m.motor.gear_ratio = get_f32(r);
  m.motor.voltage_limit_V = get_f32(r);
  for (uint8_t j = 0; j < kNumJoints; ++j) {
    m.joint[j].q_min_rad = get_f32(r);
    m.joint[j].q_max_rad = get_f32(r);
    m.joint[j].tau_max_Nm = get_f32(r);
    m.joint[j].duty_max = get_f32(r);
    m.joint[j].limit_margin_rad = get_f32(r);
  }
}

/// Offsets of the binary32 fields in the Config payload (for validation without parsing).
inline void write_payload(const PropellerCommandMsg& m, Writer& w) {
  for (uint8_t i = 0; i < kNumPropellers; ++i) put_i16(w, m.thrust_mN[i]);
}
inline void read_payload(Reader& r, PropellerCommandMsg& m) {
  for (uint8_t i = 0; i < kNumPropellers; ++i) m.thrust_mN[i] = get_i16(r);
}

inline void write_payload(const PropellerConfigMsg& m, Writer& w) {
  put_u8(w, m.points);
  for (uint8_t i = 0; i < kThrustCurveMaxPoints; ++i) put_u16(w, m.throttle[i]);
  for (uint8_t i = 0; i < kThrustCurveMaxPoints; ++i) put_f32(w, m.thrust_N[i]);
  put_f32(w, m.ramp_N_per_s);
  put_u16(w, m.failsafe_ms);
}
inline void read_payload(Reader& r, PropellerConfigMsg& m) {
  m.points = get_u8(r);
  for (uint8_t i = 0; i < kThrustCurveMaxPoints; ++i) m.throttle[i] = get_u16(r);
  for (uint8_t i = 0; i < kThrustCurveMaxPoints; ++i) m.thrust_N[i] = get_f32(r);
  m.ramp_N_per_s = get_f32(r);
  m.failsafe_ms = get_u16(r);
}

inline void write_payload(const PropellerTelemetryMsg& m, Writer& w) {
  for (uint8_t i = 0; i < kNumPropellers; ++i) put_u16(w, m.throttle[i]);
  for (uint8_t i = 0; i < kNumPropellers; ++i) put_i16(w, m.thrust_mN[i]);
  put_u16(w, m.status);
  put_u16(w, m.last_seq_received);
  put_u16(w, m.rx_rejected);
  put_u16(w, m.dshot_frames);
  put_u16(w, m.loop_time_us);
}
inline void read_payload(Reader& r, PropellerTelemetryMsg& m) {
  for (uint8_t i = 0; i < kNumPropellers; ++i) m.throttle[i] = get_u16(r);
  for (uint8_t i = 0; i < kNumPropellers; ++i) m.thrust_mN[i] = get_i16(r);
  m.status = get_u16(r);
  m.last_seq_received = get_u16(r);
  m.rx_rejected = get_u16(r);
  m.dshot_frames = get_u16(r);
  m.loop_time_us = get_u16(r);
}

const uint8_t kConfigFirstFloatOffset = 5;
const uint8_t kConfigFloatCount = 2 + 5 + kNumJoints * 5;  // 27

/// True if a payload of a known type (already length-checked) holds only acceptable values:
/// known mode, no bits beyond the four joints in masks, finite floats, a non-zero watchdog.
/// Telemetry has no invalid values (reserved bits are ignored by the host).
inline bool payload_values_valid(uint8_t type, const uint8_t* payload) {
  switch (type) {
    case kMsgJointCommand:
      return payload[0] <= kCommandActive;
    case kMsgSetZero:
      return (payload[0] & 0xF0u) == 0;
    case kMsgConfig: {
      Reader r = {payload};
      if (get_u16(r) == 0) return false;
      if (((payload[3] | payload[4]) & 0xF0u) != 0) return false;
      r.p = payload + kConfigFirstFloatOffset;
      for (uint8_t i = 0; i < kConfigFloatCount; ++i) {
        if (!finite_f(get_f32(r))) return false;
      }
      return true;
    }
    case kMsgPropellerConfig: {
      // Finite floats (thrust points, ramp); the firmware range-checks the rest.
      Reader r = {payload + 1 + kThrustCurveMaxPoints * 2};
      for (uint8_t i = 0; i < kThrustCurveMaxPoints + 1; ++i) {
        if (!finite_f(get_f32(r))) return false;
      }
      return true;
    }
    default:
      return true;
  }
}

}  // namespace detail

/// True if the message's values are acceptable on the wire (the encoder refuses others, so it never
/// produces a frame that the decoder rejects).
inline bool joint_command_valid(const JointCommandMsg& m) { return m.mode <= kCommandActive; }
inline bool set_zero_valid(const SetZeroMsg& m) { return (m.joint_mask & 0xF0u) == 0; }
inline bool propeller_config_valid(const PropellerConfigMsg& m) {
  for (uint8_t i = 0; i < kThrustCurveMaxPoints; ++i) {
    if (!finite_f(m.thrust_N[i])) return false;
  }
  return finite_f(m.ramp_N_per_s);
}
inline bool config_valid(const ConfigMsg& m) {
  if (m.watchdog_timeout_ms == 0) return false;
  if (((m.encoder_invert_mask | m.motor_invert_mask) & 0xF0u) != 0) return false;
  const MotorParamsMsg& mo = m.motor;
  if (!finite_f(m.velocity_cutoff_hz) || !finite_f(m.encoder_counts_per_rev) ||
      !finite_f(mo.resistance_ohm) || !finite_f(mo.torque_constant_Nm_per_A) ||
      !finite_f(mo.back_emf_constant_Vs_per_rad) || !finite_f(mo.gear_ratio) ||
      !finite_f(mo.voltage_limit_V)) {
    return false;
  }
  for (uint8_t j = 0; j < kNumJoints; ++j) {
    const JointLimitsMsg& l = m.joint[j];
    if (!finite_f(l.q_min_rad) || !finite_f(l.q_max_rad) || !finite_f(l.tau_max_Nm) ||
        !finite_f(l.duty_max) || !finite_f(l.limit_margin_rad)) {
      return false;
    }
  }
  return true;
}

}  // namespace protocol
}  // namespace stride
