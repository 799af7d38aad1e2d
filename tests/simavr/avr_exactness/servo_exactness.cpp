// AVR side of the servo exactness check: computes exactness_cases.h's results on the simulated
// ATmega2560 (avr-gcc 5.4, avr-libc's float) into a RAM buffer, publishes the buffer's address in
// GPIOR1 (low) / GPIOR2 (high) and then 0x7F in GPIOR0 (done). The host test reads the buffer and
// compares it byte for byte with the same computation on the host.
#include <avr/io.h>
#include <stdint.h>

#include "exactness_cases.h"

namespace ex = stride::exactness;

uint8_t g_results[ex::kSetups * ex::kBytesPerSetup];

int main() {
  ex::Writer w = {g_results, 0};
  for (uint8_t i = 0; i < ex::kSetups; ++i) ex::compute(i, w);
  const uint16_t addr = static_cast<uint16_t>(reinterpret_cast<uintptr_t>(g_results));
  GPIOR1 = static_cast<uint8_t>(addr);
  GPIOR2 = static_cast<uint8_t>(addr >> 8);
  GPIOR0 = 0x7F;  // done
  for (;;) {
  }
}
