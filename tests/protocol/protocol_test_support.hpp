// Shared helpers of the protocol tests: sample messages, feeding bytes, comparing messages.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include "protocol/protocol.h"

namespace stride::protocol::test {

using Bytes = std::vector<std::uint8_t>;

/// The bytes of one encoded frame (fails the calling test through an empty vector if 0).
inline Bytes frame_of(const Message& msg) {
  Bytes out(kMaxFrameBytes);
  const std::uint16_t n = encode_message(msg, out.data(), static_cast<std::uint16_t>(out.size()));
  out.resize(n);
  return out;
}

/// Wire payload bytes of a message, serialised directly (a padding-free way to compare two
/// messages that does not depend on the decoder under test).
inline Bytes payload_of(const Message& msg) {
  Bytes out(kMaxPayloadBytes);
  detail::Writer w{out.data()};
  switch (msg.type) {
    case kMsgJointCommand:
      detail::write_payload(msg.body.joint_command, w);
      break;
    case kMsgTelemetry:
      detail::write_payload(msg.body.telemetry, w);
      break;
    case kMsgSetZero:
      detail::write_payload(msg.body.set_zero, w);
      break;
    case kMsgConfig:
      detail::write_payload(msg.body.config, w);
      break;
    case kMsgPropellerCommand:
      detail::write_payload(msg.body.propeller_command, w);
      break;
    case kMsgPropellerConfig:
      detail::write_payload(msg.body.propeller_config, w);
      break;
    case kMsgPropellerTelemetry:
      detail::write_payload(msg.body.propeller_telemetry, w);
      break;
    default:
      break;
  }
  out.resize(static_cast<std::size_t>(w.p - out.data()));
  return out;
}

inline bool same_message(const Message& a, const Message& b) {
  return a.type == b.type && a.seq == b.seq && payload_of(a) == payload_of(b);
}

/// Pushes every byte; returns the messages accepted, in order.
inline std::vector<Message> feed(Decoder& d, const Bytes& bytes) {
  std::vector<Message> got;
  for (std::uint8_t b : bytes) {
    if (decoder_push(d, b) == kDecodeAccepted) got.push_back(d.msg);
  }
  return got;
}

inline Message joint_command_extreme(std::uint16_t seq, bool max) {
  Message m{};
  m.type = kMsgJointCommand;
  m.seq = seq;
  JointCommandMsg& c = m.body.joint_command;
  c.mode = max ? kCommandActive : kCommandDisabled;
  for (int j = 0; j < kNumJoints; ++j) {
    c.joint[j] = max ? JointSetpointMsg{32767, 32767, 0xFFFF, 0xFFFF, 32767}
                     : JointSetpointMsg{-32768, -32768, 0, 0, -32768};
  }
  return m;
}

inline Message telemetry_extreme(std::uint16_t seq, bool max) {
  Message m{};
  m.type = kMsgTelemetry;
  m.seq = seq;
  TelemetryMsg& t = m.body.telemetry;
  for (int j = 0; j < kNumJoints; ++j) {
    t.encoder_counts[j] = max ? INT32_MAX : INT32_MIN;
    t.velocity_mradps[j] = max ? INT16_MAX : INT16_MIN;
    t.duty_e4[j] = max ? INT16_MAX : INT16_MIN;
  }
  const std::uint16_t u = max ? 0xFFFF : 0;
  t.bus_voltage_mV = t.status = t.joint_flags = t.last_seq_received = t.loop_time_us =
      t.rx_rejected = u;
  return m;
}

inline Message set_zero_extreme(std::uint16_t seq, bool max) {
  Message m{};
  m.type = kMsgSetZero;
  m.seq = seq;
  m.body.set_zero.joint_mask = max ? 0x0F : 0x00;
  for (int j = 0; j < kNumJoints; ++j) m.body.set_zero.angle_100urad[j] = max ? 32767 : -32768;
  return m;
}

/// A realistic Config (STRIDE's goBILDA motors), or one with extreme finite values.
inline Message config_sample(std::uint16_t seq, bool extreme) {
  Message m{};
  m.type = kMsgConfig;
  m.seq = seq;
  ConfigMsg& c = m.body.config;
  if (extreme) {
    constexpr float kBig = 3.4028235e38f;  // FLT_MAX
    constexpr float kTiny = 1.4e-45f;      // smallest subnormal
    c.watchdog_timeout_ms = 0xFFFF;
    c.velocity_window_samples = 0xFF;
    c.encoder_invert_mask = 0x0F;
    c.motor_invert_mask = 0x0F;
    c.velocity_cutoff_hz = -kBig;
    c.encoder_counts_per_rev = kBig;
    c.motor = {kTiny, -kTiny, -0.0f, kBig, -kBig};
    for (int j = 0; j < kNumJoints; ++j) c.joint[j] = {-kBig, kBig, kTiny, -0.0f, 1.0f};
  } else {
    c.watchdog_timeout_ms = 50;
    c.velocity_window_samples = 8;
    c.encoder_invert_mask = 0x0C;
    c.motor_invert_mask = 0x0C;
    c.velocity_cutoff_hz = 50.0f;
    c.encoder_counts_per_rev = 1993.6f;
    c.motor = {1.3043f, 0.014013f, 0.018639f, 71.2f, 12.0f};
    for (int j = 0; j < kNumJoints; ++j) c.joint[j] = {-1.7f, 1.7f, 9.0f, 1.0f, 0.2f};
  }
  return m;
}

inline Message empty_message(std::uint8_t type, std::uint16_t seq) {
  Message m{};
  m.type = type;
  m.seq = seq;
  return m;
}

/// One sample of every message type, with extreme values.
inline std::vector<Message> all_samples() {
  return {
      joint_command_extreme(0, true), joint_command_extreme(1, false), telemetry_extreme(2, true),
      telemetry_extreme(3, false),    set_zero_extreme(4, true),       set_zero_extreme(5, false),
      config_sample(6, false),        config_sample(7, true),          empty_message(kMsgArm, 8),
      empty_message(kMsgDisarm, 9),   empty_message(kMsgHeartbeat, 10)};
}

}  // namespace stride::protocol::test
