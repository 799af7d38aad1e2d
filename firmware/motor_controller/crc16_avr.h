// CRC-16/CCITT-FALSE over a buffer and the Telemetry frame built with it, for the AVR: the same
// results as protocol::crc16() and protocol::encode_telemetry() (CycleBench compares both on the
// Mega; the firmware-in-the-loop tests decode every frame with the host's decoder), at 14 CPU
// cycles per byte instead of ~22. The protocol's table (crc16_table.h) is split into its high and
// low bytes, 256-aligned in RAM, so a lookup is two `ld` through Z = (table page, index) with no
// 16-bit address arithmetic. The decoder takes it through STRIDE_PROTOCOL_CRC16_BLOCK.
//
// Freestanding; on the host (firmware_logic_test) both names fall back to the protocol's own.
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

#include "protocol/crc16.h"
#include "protocol/frame.h"

namespace stride {
namespace firmware {

#if defined(__AVR__)
/// High bytes of protocol::kCrc16Table at [0, 256), low bytes at [256, 512); 256-aligned. Defined
/// once per program (main.cpp, the bench), filled by crc16_fast_init() before any frame.
extern uint8_t g_crc16_split[512];

inline void crc16_fast_init() {
  for (uint16_t i = 0; i < 256; ++i) {
    // Entry i is the register after feeding byte i into a zero register (crc16_table.h).
    const uint16_t t = protocol::crc16_update_bytewise(0, static_cast<uint8_t>(i));
    g_crc16_split[i] = static_cast<uint8_t>(t >> 8);
    g_crc16_split[256 + i] = static_cast<uint8_t>(t & 0xFFu);
  }
}

/// protocol::crc16(data, len) for len < 256 (every frame).
inline uint16_t crc16_fast(const uint8_t* data, uint16_t len) {
  uint8_t hi = 0xFF, lo = 0xFF;  // kCrcInit
  uint8_t n = static_cast<uint8_t>(len);
  if (n == 0) return protocol::kCrcInit;
  // crc = (crc << 8) ^ T[(crc >> 8) ^ byte]: new high = old low ^ T_hi[i], new low = T_lo[i].
  asm volatile(
      "1:\n\t"
      "ld __tmp_reg__, X+\n\t"
      "eor __tmp_reg__, %[hi]\n\t"
      "mov r30, __tmp_reg__\n\t"
      "ldi r31, hi8(%[tab])\n\t"
      "ld %[hi], Z\n\t"
      "eor %[hi], %[lo]\n\t"
      "inc r31\n\t"
      "ld %[lo], Z\n\t"
      "dec %[n]\n\t"
      "brne 1b\n\t"
      : [hi] "+r"(hi), [lo] "+r"(lo), [n] "+r"(n), "+x"(data)
      : [tab] "i"(g_crc16_split)
      : "r30", "r31", "memory");
  return static_cast<uint16_t>((hi << 8) | lo);
}
#else
inline void crc16_fast_init() {}
inline uint16_t crc16_fast(const uint8_t* data, uint16_t len) { return protocol::crc16(data, len); }
#endif

/// protocol::encode_telemetry(m, seq, out, >= kMaxFrameBytes) with crc16_fast: the same 53 bytes.
inline uint16_t encode_telemetry_fast(const protocol::TelemetryMsg& m, uint16_t seq, uint8_t* out) {
  protocol::detail::Writer w = {protocol::detail::payload_ptr(out)};
  protocol::detail::write_payload(m, w);
  uint8_t* raw = out + 1;
  raw[0] = protocol::kProtocolVersion;
  raw[1] = protocol::kMsgTelemetry;
  raw[2] = static_cast<uint8_t>(seq & 0xFFu);
  raw[3] = static_cast<uint8_t>(seq >> 8);
  raw[4] = protocol::kTelemetryPayloadBytes;
  const uint8_t body =
      static_cast<uint8_t>(protocol::kHeaderBytes + protocol::kTelemetryPayloadBytes);
  const uint16_t crc = crc16_fast(raw, body);
  raw[body] = static_cast<uint8_t>(crc & 0xFFu);
  raw[body + 1] = static_cast<uint8_t>(crc >> 8);
  return protocol::detail::cobs_encode_in_place(out,
                                                static_cast<uint8_t>(body + protocol::kCrcBytes));
}

}  // namespace firmware
}  // namespace stride

/// The decoder's CRC over a completed frame (protocol/decoder.h).
#define STRIDE_PROTOCOL_CRC16_BLOCK(data, len) ::stride::firmware::crc16_fast(data, len)
