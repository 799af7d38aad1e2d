// DShot frames, freestanding (firmware + host tests). A frame is 16 bits, MSB first: 11-bit
// throttle value (0 = motor stop, 1..47 commands, 48..2047 throttle), 1 telemetry-request bit,
// 4-bit checksum = XOR of the three nibbles above it. DShot300: 3.333 us per bit, a '1' high for
// 75 % of it, a '0' for 37.5 %.
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

namespace stride {
namespace firmware {

const uint16_t kDshotMinThrottle = 48;
const uint16_t kDshotMaxThrottle = 2047;

/// The 16-bit frame for an 11-bit value (values above 2047 are clamped) and telemetry bit.
inline uint16_t dshot_frame(uint16_t value, bool telemetry) {
  if (value > kDshotMaxThrottle) value = kDshotMaxThrottle;
  const uint16_t v = static_cast<uint16_t>((value << 1) | (telemetry ? 1u : 0u));
  const uint16_t crc = static_cast<uint16_t>((v ^ (v >> 4) ^ (v >> 8)) & 0x0Fu);
  return static_cast<uint16_t>((v << 4) | crc);
}

/// True if a received 16-bit frame's checksum is right; value (11 bits) and telemetry bit out.
inline bool dshot_parse(uint16_t frame, uint16_t& value, bool& telemetry) {
  const uint16_t v = static_cast<uint16_t>(frame >> 4);
  value = static_cast<uint16_t>(v >> 1);
  telemetry = (v & 1u) != 0;
  return ((v ^ (v >> 4) ^ (v >> 8)) & 0x0Fu) == (frame & 0x0Fu);
}

/// Port values at the middle of each bit for channels on port bits mask0 / mask1: bit i of the
/// output (MSB first) keeps a channel high at mid-bit iff that channel's frame bit i is 1.
inline void dshot_mid_values(uint16_t frame0, uint8_t mask0, uint16_t frame1, uint8_t mask1,
                             uint8_t low, uint8_t out[16]) {
  for (uint8_t i = 0; i < 16; ++i) {
    const uint16_t bit = static_cast<uint16_t>(0x8000u >> i);
    uint8_t v = low;
    if (frame0 & bit) v = static_cast<uint8_t>(v | mask0);
    if (frame1 & bit) v = static_cast<uint8_t>(v | mask1);
    out[i] = v;
  }
}

}  // namespace firmware
}  // namespace stride
