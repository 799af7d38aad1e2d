// Cycle markers for simavr: the firmware writes a phase id to GPIOR0 at the start of a phase and
// id | 0x80 at its end (one `out` instruction each, 1 CPU cycle); tools/simavr_host accumulates
// the cycles in between per id. On hardware GPIOR0 is a spare register, so the markers stay in
// the flashed firmware and the measured code is the shipped code. Host builds: no-ops.
#pragma once

#if defined(STRIDE_FW_MARK_BEGIN)
// Defined by the includer (tests/simavr/avr_bench measures whole functions with its own ids).
#elif defined(__AVR__)
#include <avr/io.h>
#define STRIDE_FW_MARK_BEGIN(id) (GPIOR0 = (id))
#define STRIDE_FW_MARK_END(id) (GPIOR0 = (0x80 | (id)))
#else
#define STRIDE_FW_MARK_BEGIN(id) ((void)0)
#define STRIDE_FW_MARK_END(id) ((void)0)
#endif

namespace stride {
namespace firmware {
/// Marker ids (tools/simavr_host/main.cpp names them).
enum Marker {
  kMarkCycle = 1,       ///< one control cycle: tick seen -> telemetry queued
  kMarkServoAll = 2,    ///< controller_cycle(): 4 x (estimator + servo_update)
  kMarkTelemetry = 3,   ///< telemetry fill (in the cycle)
  kMarkDecodeByte = 4,  ///< one decode run: up to the ring's end, an accepted frame or a tick
  kMarkHandle = 5,      ///< controller_handle() of one accepted frame
  kMarkEstimator = 6,   ///< one joint's velocity estimator
  kMarkServo = 7,       ///< one joint's servo_update
  kMarkEncode = 8,      ///< telemetry COBS + CRC encode and TX start (between cycles)
  kMarkDshot = 10,      ///< disturbance: one DShot frame to both ESCs (interrupts off)
  kMarkPropCycle = 11,  ///< disturbance: one control cycle
};
}  // namespace firmware
}  // namespace stride
