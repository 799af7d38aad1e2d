// Streaming frame decoder: one byte at a time, for the AVR main loop (fed from the UART ISR's ring
// buffer) and for the host's read loop. Constant work per byte (one COBS step: store the byte),
// plus, when a frame completes, one CRC pass over it and one payload parse; no heap, one 120-byte
// buffer. The CRC runs once per frame rather than per byte because a tight loop over the buffer
// costs the AVR a third of the per-byte bookkeeping it replaces (tests/simavr CycleBench).
//
// Every 0x00 ends exactly one decode attempt, so the decoder resynchronises on the first
// delimiter after any garbage: bytes before it are rejected as one frame (and counted once), the
// next frame decodes normally. Garbage *without* a 0x00 merges with the frame that follows it, and
// both are lost together; that is why senders may put a 0x00 in front of their first frame.
//
// Checks, in this order, each with its own counter: overflow (too_long), COBS structure (bad_cobs),
// minimum size (too_short), CRC (bad_crc), protocol version (bad_version), known type (bad_type),
// payload length vs header and vs type (bad_length), field values (bad_value). The CRC is checked
// before any header field is trusted.
//
// Freestanding (as src/control/servo): C++11 subset, no std::, no heap, no exceptions.
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

#include "protocol/crc16.h"
#include "protocol/messages.h"

// A platform may supply its own CRC over a buffer, with crc16()'s result, by defining this before
// the first include (the motor-controller firmware's AVR assembly loop, firmware/motor_controller/
// crc16_avr.h).
#ifndef STRIDE_PROTOCOL_CRC16_BLOCK
#define STRIDE_PROTOCOL_CRC16_BLOCK(data, len) ::stride::protocol::crc16(data, len)
#endif

namespace stride {
namespace protocol {

/// What one decoder_push() did.
enum DecodeResult : uint8_t {
  kDecodePending = 0,  ///< byte consumed inside a frame
  kDecodeEmpty,        ///< a delimiter with nothing before it (idle line, leading 0x00): ignored
  kDecodeAccepted,     ///< a valid frame completed; decoder.msg holds it
  kRejectTooLong,      ///< more than kMaxRawBytes decoded bytes
  kRejectCobs,         ///< a COBS code pointed past the delimiter (truncated frame)
  kRejectTooShort,     ///< fewer bytes than header + CRC
  kRejectCrc,          ///< CRC mismatch
  kRejectVersion,      ///< CRC fine, protocol version differs from kProtocolVersion
  kRejectType,         ///< unknown message type
  kRejectLength,       ///< header length disagrees with the frame or with the type's size
  kRejectValue,        ///< a field holds a value the wire refuses (mode, mask, NaN, watchdog 0)
};

/// Counters of a decoder, since reset. uint32_t: at 1 kHz they wrap after 49 days.
struct DecoderStats {
  uint32_t accepted;
  uint32_t too_long;
  uint32_t bad_cobs;
  uint32_t too_short;
  uint32_t bad_crc;
  uint32_t bad_version;
  uint32_t bad_type;
  uint32_t bad_length;
  uint32_t bad_value;
  /// Frames missing between accepted ones, from sequence gaps (not a rejection).
  uint32_t seq_lost;
  /// Accepted frames whose seq did not move forward by 1..32767: a repeated frame or a restarted
  /// sender (not a rejection; the seq bookkeeping restarts from the new value).
  uint32_t seq_jumps;
};

/// Sum of all rejection counters.
inline uint32_t rejected_total(const DecoderStats& s) {
  return s.too_long + s.bad_cobs + s.too_short + s.bad_crc + s.bad_version + s.bad_type +
         s.bad_length + s.bad_value;
}

/// Decoder state. Zero-initialise it (`Decoder d = {};`, or a static) or call decoder_reset().
struct Decoder {
  uint8_t buf[kMaxRawBytes];  ///< decoded bytes of the frame in progress
  uint8_t len;                ///< bytes in buf
  uint8_t block_left;         ///< data bytes left in the current COBS block; 0: next is a code
  uint8_t block_code;         ///< code of the current block; 0 before the frame's first code
  uint8_t overflow;           ///< 1 once the frame outgrew buf: drop bytes until the delimiter
  uint16_t crc;               ///< CRC of buf[0 .. len - 2) of the last frame long enough to judge
  uint8_t have_seq;           ///< 1 once a frame was accepted (last_seq is meaningful)
  uint16_t last_seq;          ///< seq of the last accepted frame
  Message msg;                ///< the last accepted message (valid once stats.accepted > 0)
  DecoderStats stats;
};

/// Back to the power-on state: no frame in progress, counters and last message cleared.
inline void decoder_reset(Decoder& d) { __builtin_memset(&d, 0, sizeof d); }

/// Sequence distance from prev to seq modulo 2^16 (1 = the next frame).
inline uint16_t seq_delta(uint16_t prev, uint16_t seq) { return static_cast<uint16_t>(seq - prev); }

namespace detail {

inline void decoder_append(Decoder& d, uint8_t byte) {
  const uint8_t len = d.len;
  if (len >= kMaxRawBytes) {
    d.overflow = 1;
    return;
  }
  d.buf[len] = byte;
  d.len = static_cast<uint8_t>(len + 1u);
}

/// Judges the completed frame in d.buf; on success parses it into d.msg.
inline DecodeResult decoder_finish(Decoder& d) {
  if (d.overflow) return kRejectTooLong;
  if (d.block_left != 0) return kRejectCobs;
  if (d.len < kHeaderBytes + kCrcBytes) return kRejectTooShort;
  // The last two bytes are the CRC field; the CRC covers everything before them.
  d.crc = STRIDE_PROTOCOL_CRC16_BLOCK(d.buf, static_cast<uint16_t>(d.len - kCrcBytes));
  const uint16_t crc_rx = static_cast<uint16_t>(d.buf[d.len - 2] | (d.buf[d.len - 1] << 8));
  if (crc_rx != d.crc) return kRejectCrc;
  if (d.buf[0] != kProtocolVersion) return kRejectVersion;
  const uint8_t type = d.buf[1];
  const int16_t expected_len = payload_size(type);
  if (expected_len < 0) return kRejectType;
  const uint8_t payload_len = d.buf[4];
  if (payload_len != d.len - kHeaderBytes - kCrcBytes || payload_len != expected_len) {
    return kRejectLength;
  }
  const uint8_t* payload = d.buf + kHeaderBytes;
  if (!payload_values_valid(type, payload)) return kRejectValue;

  d.msg.type = type;
  d.msg.seq = static_cast<uint16_t>(d.buf[2] | (d.buf[3] << 8));
  Reader r = {payload};
  switch (type) {
    case kMsgJointCommand:
      read_payload(r, d.msg.body.joint_command);
      break;
    case kMsgTelemetry:
      read_payload(r, d.msg.body.telemetry);
      break;
    case kMsgSetZero:
      read_payload(r, d.msg.body.set_zero);
      break;
    case kMsgConfig:
      read_payload(r, d.msg.body.config);
      break;
    case kMsgPropellerCommand:
      read_payload(r, d.msg.body.propeller_command);
      break;
    case kMsgPropellerConfig:
      read_payload(r, d.msg.body.propeller_config);
      break;
    case kMsgPropellerTelemetry:
      read_payload(r, d.msg.body.propeller_telemetry);
      break;
    default:  // Arm, Disarm, Heartbeat: no payload
      break;
  }
  if (d.have_seq) {
    const uint16_t delta = seq_delta(d.last_seq, d.msg.seq);
    if (delta >= 1 && delta < 0x8000u) {
      d.stats.seq_lost += static_cast<uint16_t>(delta - 1);
    } else {
      ++d.stats.seq_jumps;
    }
  }
  d.have_seq = 1;
  d.last_seq = d.msg.seq;
  return kDecodeAccepted;
}

inline void count(DecoderStats& s, DecodeResult r) {
  switch (r) {
    case kDecodeAccepted:
      ++s.accepted;
      break;
    case kRejectTooLong:
      ++s.too_long;
      break;
    case kRejectCobs:
      ++s.bad_cobs;
      break;
    case kRejectTooShort:
      ++s.too_short;
      break;
    case kRejectCrc:
      ++s.bad_crc;
      break;
    case kRejectVersion:
      ++s.bad_version;
      break;
    case kRejectType:
      ++s.bad_type;
      break;
    case kRejectLength:
      ++s.bad_length;
      break;
    case kRejectValue:
      ++s.bad_value;
      break;
    default:  // pending, empty: not frames
      break;
  }
}

}  // namespace detail

namespace detail {

/// decoder_push() for every byte: the delimiter, code bytes, overflow. Out of line so that the
/// inline fast path below stays small where a firmware's receive loop calls it.
#if defined(__GNUC__)
__attribute__((noinline))
#endif
inline DecodeResult
decoder_push_any(Decoder& d, uint8_t byte) {
  if (byte == 0x00) {
    const bool empty = d.block_code == 0 && !d.overflow;
    const DecodeResult r = empty ? kDecodeEmpty : decoder_finish(d);
    count(d.stats, r);
    d.len = 0;
    d.block_left = 0;
    d.block_code = 0;
    d.overflow = 0;
    return r;
  }
  if (d.overflow) return kDecodePending;
  if (d.block_left == 0) {
    // A code byte. The previous block (if any, and shorter than 254 bytes) ended in a 0x00 that
    // COBS removed; the frame's last block does not, which is why the zero is added only now.
    if (d.block_code != 0 && d.block_code != 0xFF) decoder_append(d, 0x00);
    d.block_code = byte;
    d.block_left = static_cast<uint8_t>(byte - 1);
  } else {
    decoder_append(d, byte);
    --d.block_left;
  }
  return kDecodePending;
}

}  // namespace detail

/// Feeds one received byte. Returns kDecodeAccepted when it completed a valid frame (then d.msg
/// holds the message until the next accepted frame), a kReject* reason when it completed an
/// invalid one (d.msg keeps the previous good message), else kDecodePending / kDecodeEmpty.
inline DecodeResult decoder_push(Decoder& d, uint8_t byte) {
  // The common cases inline, doing exactly what decoder_push_any would: a data byte (store it,
  // count down the block) or a code byte (the implied 0x00 of the previous block, a new block),
  // with room in buf. The delimiter, overflow and a full buf go out of line.
  if (byte != 0x00 && !d.overflow) {
    const uint8_t len = d.len;
    const uint8_t left = d.block_left;
    if (left != 0) {
      if (len < kMaxRawBytes) {
        d.buf[len] = byte;
        d.len = static_cast<uint8_t>(len + 1u);
        d.block_left = static_cast<uint8_t>(left - 1u);
        return kDecodePending;
      }
    } else {
      const uint8_t code = d.block_code;
      if (code == 0 || code == 0xFF) {
        d.block_code = byte;
        d.block_left = static_cast<uint8_t>(byte - 1u);
        return kDecodePending;
      }
      if (len < kMaxRawBytes) {
        d.buf[len] = 0x00;
        d.len = static_cast<uint8_t>(len + 1u);
        d.block_code = byte;
        d.block_left = static_cast<uint8_t>(byte - 1u);
        return kDecodePending;
      }
    }
  }
  return detail::decoder_push_any(d, byte);
}

/// Feeds up to n bytes from p, stopping right after the first 0x00 (whatever it completed:
/// accepted, rejected, or an empty delimiter); used = bytes consumed. Returns what that
/// delimiter's decoder_push() returned, or kDecodePending if all n bytes were consumed without
/// one. Exactly the state, counters and results of decoder_push() on the same bytes (tests/protocol
/// compares both on random streams); it keeps the frame's position, block and code in locals,
/// which on the AVR saves two thirds of the per-byte cost (tests/simavr CycleBench).
inline DecodeResult decoder_push_bytes(Decoder& d, const uint8_t* p, uint8_t n, uint8_t& used) {
  uint8_t i = 0;
  DecodeResult r = kDecodePending;
  while (i < n) {
    if (!d.overflow) {
      uint8_t len = d.len;
      uint8_t left = d.block_left;
      uint8_t code = d.block_code;
      while (i < n) {
        const uint8_t b = p[i];
        if (b == 0x00) break;
        if (left != 0) {  // a data byte
          if (len >= kMaxRawBytes) break;
          d.buf[len] = b;
          ++len;
          --left;
        } else {  // a code byte, after the implied 0x00 of the previous block
          if (code != 0 && code != 0xFF) {
            if (len >= kMaxRawBytes) break;
            d.buf[len] = 0x00;
            ++len;
          }
          code = b;
          left = static_cast<uint8_t>(b - 1u);
        }
        ++i;
      }
      d.len = len;
      d.block_left = left;
      d.block_code = code;
      if (i == n) break;
    }
    // A delimiter, a byte that overflows buf, or a byte of an overflowed frame.
    r = detail::decoder_push_any(d, p[i]);
    ++i;
    if (p[i - 1] == 0x00) break;
  }
  used = i;
  return r;
}

}  // namespace protocol
}  // namespace stride
