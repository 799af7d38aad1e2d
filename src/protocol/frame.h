// Frame encoding: [version | type | seq | payload length | payload | CRC-16], COBS-encoded, then
// one 0x00 delimiter. COBS removes every 0x00 from the frame, so the delimiter is unambiguous
// whatever the field values are (upstream's 's'...'e' framing broke on any 0x65 data byte).
//
// Every encoder writes into a caller buffer and returns the number of bytes to send (delimiter
// included), or 0 if the buffer is too small or the message holds a value the wire refuses; it
// never allocates. out_size >= kMaxFrameBytes is always enough.
//
// Freestanding (as src/control/servo): C++11 subset, no std::, no heap, no exceptions.
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

#include "protocol/crc16.h"
#include "protocol/messages.h"

namespace stride {
namespace protocol {
namespace detail {

/// COBS-encodes buf[1 .. raw_len] in place into buf[0 .. raw_len], then writes the delimiter at
/// buf[raw_len + 1]; returns raw_len + 2. raw_len <= 253: then no block reaches the 254-byte COBS
/// limit, every data byte keeps its position, and each 0x00 simply becomes the distance to the
/// next one (the first code lands in buf[0]), so no second buffer is needed.
inline uint16_t cobs_encode_in_place(uint8_t* buf, uint8_t raw_len) {
  uint8_t code_pos = 0;
  uint8_t code = 1;
  for (uint8_t i = 1; i <= raw_len; ++i) {
    if (buf[i] == 0) {
      buf[code_pos] = code;
      code_pos = i;
      code = 1;
    } else {
      ++code;
    }
  }
  buf[code_pos] = code;
  buf[raw_len + 1] = 0;
  return static_cast<uint16_t>(raw_len + 2);
}

/// Where an encoder writes the payload inside its output buffer (after the COBS code byte and the
/// header).
inline uint8_t* payload_ptr(uint8_t* out) { return out + 1 + kHeaderBytes; }

/// Completes a frame whose payload_len payload bytes are already at payload_ptr(out): writes the
/// header, appends the CRC (little-endian, over header + payload), COBS-encodes and delimits.
/// Returns the frame length. version is a parameter only so tests can forge other versions.
inline uint16_t finish_frame(uint8_t* out, uint8_t version, uint8_t type, uint16_t seq,
                             uint8_t payload_len) {
  uint8_t* raw = out + 1;
  raw[0] = version;
  raw[1] = type;
  raw[2] = static_cast<uint8_t>(seq & 0xFFu);
  raw[3] = static_cast<uint8_t>(seq >> 8);
  raw[4] = payload_len;
  const uint8_t body_len = static_cast<uint8_t>(kHeaderBytes + payload_len);
  const uint16_t crc = crc16(raw, body_len);
  raw[body_len] = static_cast<uint8_t>(crc & 0xFFu);
  raw[body_len + 1] = static_cast<uint8_t>(crc >> 8);
  return cobs_encode_in_place(out, static_cast<uint8_t>(body_len + kCrcBytes));
}

/// Serialises a payload struct and finishes the frame; 0 if out is too small.
template <typename Msg>
inline uint16_t encode_payload(const Msg& msg, uint8_t type, uint16_t seq, uint8_t* out,
                               uint16_t out_size) {
  const int16_t payload_len = payload_size(type);
  if (out == nullptr || payload_len < 0 || out_size < frame_size(type)) return 0;
  Writer w = {payload_ptr(out)};
  write_payload(msg, w);
  return finish_frame(out, kProtocolVersion, type, seq, static_cast<uint8_t>(payload_len));
}

/// An empty-payload frame; 0 if out is too small.
inline uint16_t encode_empty(uint8_t type, uint16_t seq, uint8_t* out, uint16_t out_size) {
  if (out == nullptr || out_size < frame_size(type)) return 0;
  return finish_frame(out, kProtocolVersion, type, seq, 0);
}

}  // namespace detail

/// JointCommand frame (50 bytes); 0 if the mode is unknown or out is too small.
inline uint16_t encode_joint_command(const JointCommandMsg& msg, uint16_t seq, uint8_t* out,
                                     uint16_t out_size) {
  if (!joint_command_valid(msg)) return 0;
  return detail::encode_payload(msg, kMsgJointCommand, seq, out, out_size);
}

/// Telemetry frame (53 bytes); 0 if out is too small.
inline uint16_t encode_telemetry(const TelemetryMsg& msg, uint16_t seq, uint8_t* out,
                                 uint16_t out_size) {
  return detail::encode_payload(msg, kMsgTelemetry, seq, out, out_size);
}

/// SetZero frame (18 bytes); 0 if the mask names joints beyond the fourth or out is too small.
inline uint16_t encode_set_zero(const SetZeroMsg& msg, uint16_t seq, uint8_t* out,
                                uint16_t out_size) {
  if (!set_zero_valid(msg)) return 0;
  return detail::encode_payload(msg, kMsgSetZero, seq, out, out_size);
}

/// Config frame (122 bytes); 0 if a float is NaN/inf, the watchdog is 0, a mask names joints
/// beyond the fourth, or out is too small.
inline uint16_t encode_config(const ConfigMsg& msg, uint16_t seq, uint8_t* out, uint16_t out_size) {
  if (!config_valid(msg)) return 0;
  return detail::encode_payload(msg, kMsgConfig, seq, out, out_size);
}

/// Arm / Disarm / Heartbeat frames (9 bytes each); 0 if out is too small.
inline uint16_t encode_arm(uint16_t seq, uint8_t* out, uint16_t out_size) {
  return detail::encode_empty(kMsgArm, seq, out, out_size);
}
inline uint16_t encode_disarm(uint16_t seq, uint8_t* out, uint16_t out_size) {
  return detail::encode_empty(kMsgDisarm, seq, out, out_size);
}
inline uint16_t encode_heartbeat(uint16_t seq, uint8_t* out, uint16_t out_size) {
  return detail::encode_empty(kMsgHeartbeat, seq, out, out_size);
}

/// Propeller frames (13, 64 and 27 bytes); 0 if out is too small (or a Config float is not finite).
inline uint16_t encode_propeller_command(const PropellerCommandMsg& msg, uint16_t seq, uint8_t* out,
                                         uint16_t out_size) {
  return detail::encode_payload(msg, kMsgPropellerCommand, seq, out, out_size);
}
inline uint16_t encode_propeller_config(const PropellerConfigMsg& msg, uint16_t seq, uint8_t* out,
                                        uint16_t out_size) {
  if (!propeller_config_valid(msg)) return 0;
  return detail::encode_payload(msg, kMsgPropellerConfig, seq, out, out_size);
}
inline uint16_t encode_propeller_telemetry(const PropellerTelemetryMsg& msg, uint16_t seq,
                                           uint8_t* out, uint16_t out_size) {
  return detail::encode_payload(msg, kMsgPropellerTelemetry, seq, out, out_size);
}

/// Any decoded Message, with its own type and seq (re-encodes what the decoder accepted); 0 for an
/// unknown type, a refused value, or a too small out.
inline uint16_t encode_message(const Message& msg, uint8_t* out, uint16_t out_size) {
  switch (msg.type) {
    case kMsgJointCommand:
      return encode_joint_command(msg.body.joint_command, msg.seq, out, out_size);
    case kMsgTelemetry:
      return encode_telemetry(msg.body.telemetry, msg.seq, out, out_size);
    case kMsgSetZero:
      return encode_set_zero(msg.body.set_zero, msg.seq, out, out_size);
    case kMsgConfig:
      return encode_config(msg.body.config, msg.seq, out, out_size);
    case kMsgPropellerCommand:
      return encode_propeller_command(msg.body.propeller_command, msg.seq, out, out_size);
    case kMsgPropellerConfig:
      return encode_propeller_config(msg.body.propeller_config, msg.seq, out, out_size);
    case kMsgPropellerTelemetry:
      return encode_propeller_telemetry(msg.body.propeller_telemetry, msg.seq, out, out_size);
    case kMsgArm:
    case kMsgDisarm:
    case kMsgHeartbeat:
      return detail::encode_empty(msg.type, msg.seq, out, out_size);
    default:
      return 0;
  }
}

}  // namespace protocol
}  // namespace stride
