// 4x quadrature decoding, freestanding (compiled into the firmware's encoder ISRs and into the
// host unit tests).
//
// The state of one encoder is s = (A << 1) | B. Every edge of A or B runs one table lookup on
// (previous s << 2) | current s. The forward Gray sequence is AB = 00 -> 01 -> 11 -> 10 -> 00
// (+1 per edge, so 4 counts per encoder line cycle); the reverse sequence counts -1; no change
// counts 0; a change of both bits at once (an edge was missed: the ISR was delayed past the next
// edge) cannot be attributed to a direction, counts 0 and is reported as an error so it is visible
// instead of silently drifting.
//
// 4x counting at the goBILDA 5203 71.2:1 gives 28 counts per motor revolution x 71.2 = 1993.6
// counts per output revolution (upstream counted rising edges of A only: 1x, 498.4 counts/rev).
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

namespace stride {
namespace firmware {

/// Count increment for index (prev_state << 2) | state; 0 for no change and for the invalid
/// double transitions (indices 3, 6, 9, 12), see quadrature_is_error().
static const int8_t kQuadratureTable[16] = {
    0,  +1, -1, 0,   // from 00: to 00, 01 (+), 10 (-), 11 (error)
    -1, 0,  0,  +1,  // from 01: to 00 (-), 01, 10 (error), 11 (+)
    +1, 0,  0,  -1,  // from 10: to 00 (+), 01 (error), 10, 11 (-)
    0,  -1, +1, 0,   // from 11: to 00 (error), 01 (-), 10 (+), 11
};

/// Quadrature state of the two channel levels (each 0 or nonzero).
inline uint8_t quadrature_state(uint8_t a, uint8_t b) {
  return static_cast<uint8_t>((a ? 2u : 0u) | (b ? 1u : 0u));
}

/// True if prev -> state changed both channels at once (a missed edge).
inline bool quadrature_is_error(uint8_t prev, uint8_t state) { return ((prev ^ state) & 3u) == 3u; }

/// One encoder's decoder. Lives in the ISR; the firmware declares instances volatile and reads
/// count with interrupts off (an int32 is four byte loads on AVR).
struct QuadratureDecoder {
  int32_t count;    ///< 4x counts since reset (raw: before SetZero offset and inversion)
  uint8_t state;    ///< last (A << 1) | B
  uint16_t errors;  ///< double transitions seen (saturating)
};

/// Initialises the decoder at the current pin levels, count 0.
inline void quadrature_reset(QuadratureDecoder& d, uint8_t state) {
  d.count = 0;
  d.state = static_cast<uint8_t>(state & 3u);
  d.errors = 0;
}

/// Feeds the current state (called on every edge of A or B, and harmlessly on edges of other
/// pins that share the interrupt: no change counts 0).
inline void quadrature_update(QuadratureDecoder& d, uint8_t state) {
  state = static_cast<uint8_t>(state & 3u);
  const uint8_t idx = static_cast<uint8_t>((d.state << 2) | state);
  d.count += kQuadratureTable[idx];
  if (quadrature_is_error(d.state, state) && d.errors != 0xFFFFu) ++d.errors;
  d.state = state;
}

}  // namespace firmware
}  // namespace stride
