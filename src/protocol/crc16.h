// CRC-16/CCITT-FALSE for the Pi <-> Arduino frames: poly 0x1021, init 0xFFFF, no reflection, no
// final XOR; check value 0x29B1 over "123456789". The same polynomial as avr-libc's
// _crc_xmodem_update (which only differs in its 0x0000 init), so firmware may swap in that asm
// routine without changing the wire.
//
// Table-free on purpose: a 256-entry uint16_t table costs 512 bytes of the Mega's 8 KiB RAM
// unless it is placed in PROGMEM (which needs avr/pgmspace.h and lpm reads in this shared header).
// The byte-at-a-time shift/xor form below needs no table and no per-bit loop.
//
// Freestanding (as src/control/servo): C++11 subset, no std::, no heap, no exceptions.
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

namespace stride {
namespace protocol {

/// Initial value of the CRC register (CRC-16/CCITT-FALSE).
const uint16_t kCrcInit = 0xFFFFu;

/// Feeds one byte into the CRC register. Equivalent to eight steps of the MSB-first bitwise
/// algorithm with polynomial 0x1021 (the test compares both for every register and byte value).
inline uint16_t crc16_update(uint16_t crc, uint8_t byte) {
  // All arithmetic in uint16_t after each step: int is 16 bits on AVR and 32 on the host, and the
  // explicit casts keep both identical (and -Wconversion quiet).
  uint16_t x = static_cast<uint16_t>((crc >> 8) ^ byte);
  x = static_cast<uint16_t>(x ^ (x >> 4));
  return static_cast<uint16_t>((crc << 8) ^ (x << 12) ^ (x << 5) ^ x);
}

/// CRC-16/CCITT-FALSE of len bytes.
inline uint16_t crc16(const uint8_t* data, uint16_t len) {
  uint16_t crc = kCrcInit;
  for (uint16_t i = 0; i < len; ++i) crc = crc16_update(crc, data[i]);
  return crc;
}

}  // namespace protocol
}  // namespace stride
