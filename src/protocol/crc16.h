// CRC-16/CCITT-FALSE for the Pi <-> Arduino frames: poly 0x1021, init 0xFFFF, no reflection, no
// final XOR; check value 0x29B1 over "123456789". The same polynomial as avr-libc's
// _crc_xmodem_update (which only differs in its 0x0000 init), so firmware may swap in that asm
// routine without changing the wire.
//
// Two equivalent forms: the table-free byte-wise shift/xor form (host; no table, no per-bit loop)
// and, on the AVR, a 256-entry table in flash (crc16_table.h). The shift/xor form measured 71 CPU
// cycles per byte on the ATmega2560 (avr-gcc 5.4 has no barrel shifter to lean on: x << 12 and
// x << 5 are loops of single shifts), the table ~4x less (docs/firmware.md "CPU budget"); at
// 1 kHz the firmware runs the CRC over ~100 bytes per cycle.
//
// Freestanding (as src/control/servo): C++11 subset, no std::, no heap, no exceptions.
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

#include "protocol/crc16_table.h"

namespace stride {
namespace protocol {

/// Initial value of the CRC register (CRC-16/CCITT-FALSE).
const uint16_t kCrcInit = 0xFFFFu;

/// Feeds one byte into the CRC register, table-free. Equivalent to eight steps of the MSB-first
/// bitwise algorithm with polynomial 0x1021 (the test compares both for every register and byte).
inline uint16_t crc16_update_bytewise(uint16_t crc, uint8_t byte) {
  // All arithmetic in uint16_t after each step: int is 16 bits on AVR and 32 on the host, and the
  // explicit casts keep both identical (and -Wconversion quiet).
  uint16_t x = static_cast<uint16_t>((crc >> 8) ^ byte);
  x = static_cast<uint16_t>(x ^ (x >> 4));
  return static_cast<uint16_t>((crc << 8) ^ (x << 12) ^ (x << 5) ^ x);
}

/// Feeds one byte into the CRC register: the table form on the AVR (flash reads), the table-free
/// form elsewhere; both give crc16_update_bytewise's result (tests/protocol).
inline uint16_t crc16_update(uint16_t crc, uint8_t byte) {
#if defined(__AVR__)
  const uint8_t i = static_cast<uint8_t>((crc >> 8) ^ byte);
  return static_cast<uint16_t>((crc << 8) ^ pgm_read_word(&kCrc16Table[i]));
#else
  return crc16_update_bytewise(crc, byte);
#endif
}

/// The table form, for the host test (the AVR's crc16_update, with a plain array read).
inline uint16_t crc16_update_table(uint16_t crc, uint8_t byte) {
#if defined(__AVR__)
  return crc16_update(crc, byte);
#else
  const uint8_t i = static_cast<uint8_t>((crc >> 8) ^ byte);
  return static_cast<uint16_t>((crc << 8) ^ kCrc16Table[i]);
#endif
}

/// CRC-16/CCITT-FALSE of len bytes.
inline uint16_t crc16(const uint8_t* data, uint16_t len) {
  uint16_t crc = kCrcInit;
  for (uint16_t i = 0; i < len; ++i) crc = crc16_update(crc, data[i]);
  return crc;
}

}  // namespace protocol
}  // namespace stride
