// Single-producer single-consumer byte ring for the UART: the RX ISR pushes, the main loop pops.
// Freestanding (firmware + host tests).
//
// 256 entries with uint8_t indices: the indices wrap by themselves, each is written by one side
// only and is a single byte (an atomic load/store on AVR), so neither side needs to disable
// interrupts. One slot stays empty to tell full from empty: 255 bytes = 2.5 ms of traffic at
// 1 Mbaud, more than two control cycles' worth (a JointCommand frame is 50 bytes per cycle).
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

namespace stride {
namespace firmware {

struct ByteRing {
  uint8_t data[256];
  volatile uint8_t head;  ///< next slot to write (producer only)
  volatile uint8_t tail;  ///< next slot to read (consumer only)
};

/// Producer side; false (byte dropped) if full.
inline bool ring_push(ByteRing& r, uint8_t byte) {
  const uint8_t head = r.head;
  const uint8_t next = static_cast<uint8_t>(head + 1u);
  if (next == r.tail) return false;
  r.data[head] = byte;
  r.head = next;  // published after the data byte is stored
  return true;
}

/// Consumer side; false if empty.
inline bool ring_pop(ByteRing& r, uint8_t& byte) {
  const uint8_t tail = r.tail;
  if (tail == r.head) return false;
  byte = r.data[tail];
  r.tail = static_cast<uint8_t>(tail + 1u);
  return true;
}

/// Bytes waiting.
inline uint8_t ring_size(const ByteRing& r) { return static_cast<uint8_t>(r.head - r.tail); }

}  // namespace firmware
}  // namespace stride
