// Arming state machine and command watchdog of the motor controller, freestanding C++11: the
// firmware (firmware/motor_controller) runs it, and the simulation's model of the Mega
// (src/sim/mujoco_backend) runs the same source, so a stalled host trips the same 50 ms watchdog.
//
// States: disarmed (power-on), armed, faulted (latched). Motors may be driven only when armed and
// no fault is latched; in every other state the firmware brakes all four H-bridges.
//   - Arm: accepted only once a valid Config has been applied and all four encoders have been
//     zeroed (an unzeroed PD loop would servo to a wrong pose). It clears latched faults, drops any
//     command received before it (a stale command is never replayed) and restarts the watchdog:
//     the host has one timeout to send its first command.
//   - Disarm: motors off, no fault.
//   - Watchdog: armed and no valid JointCommand for >= timeout ms -> fault latched (watchdog).
//     Time is the control tick count (1 ms), so the bound is exact to one tick.
//   - Servo invalid input, bus undervoltage while armed -> fault latched.
// A latched fault stays until the next accepted Arm. The watchdog runs only while armed: when
// disarmed the motors are off anyway and there is nothing to time out.
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

namespace stride {
namespace servo {

/// Causes of a latched fault (bit values equal protocol::StatusFlag's, so they OR into status).
enum FaultCause : uint16_t {
  kFaultWatchdog = 1u << 4,        ///< protocol::kStatusWatchdog
  kFaultInvalidCommand = 1u << 5,  ///< protocol::kStatusInvalidCommand
  kFaultUndervoltage = 1u << 7,    ///< protocol::kStatusBusUndervoltage
};

/// Default command watchdog (ms) until a Config sets another.
const uint16_t kDefaultWatchdogTimeoutMs = 50;

struct Safety {
  uint8_t armed;             ///< the host armed and has not disarmed since
  uint16_t fault;            ///< latched FaultCause bits; nonzero = faulted
  uint32_t last_command_ms;  ///< tick of the last valid JointCommand (or of the Arm)
  uint16_t timeout_ms;       ///< watchdog timeout, >= 1
};

inline void safety_init(Safety& s) {
  s.armed = 0;
  s.fault = 0;
  s.last_command_ms = 0;
  s.timeout_ms = kDefaultWatchdogTimeoutMs;
}

/// True if the H-bridges may be driven.
inline bool safety_enabled(const Safety& s) { return s.armed != 0 && s.fault == 0; }

/// Arm request at tick now_ms; permitted = configured and zeroed. Returns true if armed.
inline bool safety_arm(Safety& s, uint32_t now_ms, bool permitted) {
  if (!permitted) return false;
  s.armed = 1;
  s.fault = 0;
  s.last_command_ms = now_ms;
  return true;
}

inline void safety_disarm(Safety& s) { s.armed = 0; }

/// A valid JointCommand was accepted at tick now_ms (feeds the watchdog).
inline void safety_command(Safety& s, uint32_t now_ms) { s.last_command_ms = now_ms; }

/// Latches a fault (only while armed: a disarmed robot has nothing to stop).
inline void safety_fault(Safety& s, uint16_t cause) {
  if (s.armed) s.fault = static_cast<uint16_t>(s.fault | cause);
}

/// Once per control tick, before the outputs are computed: latches the watchdog fault if the last
/// command (or the Arm) is timeout_ms or more ticks old. Unsigned difference: wraps correctly.
inline void safety_tick(Safety& s, uint32_t now_ms) {
  if (!s.armed || s.fault != 0) return;
  if (now_ms - s.last_command_ms >= s.timeout_ms) s.fault |= kFaultWatchdog;
}

}  // namespace servo
}  // namespace stride
