// The joint servo below the controller: one joint's PD + feed-forward set-point to an H-bridge
// duty cycle, with the motor's back-EMF compensated (paper eq. 12), in float: the reference model.
// The firmware and the simulation run its integer form (fixed_servo.h), which is tested against
// this one (tests/servo/fixed_servo_test.cpp).
//
// Freestanding (see motor_model.h): C++11 subset, no std::, no heap, no exceptions, float only.
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

#include "control/servo/motor_model.h"

namespace stride {
namespace servo {

/// Values of ServoCommand::mode. They equal stride::JointMode (core/types.hpp, host-only C++20,
/// which this header must not include): kDisabled = 0, kDamping = 1, kActive = 2, so the host
/// converts with static_cast<uint8_t>(JointMode) and the wire carries the same byte.
enum ServoMode : uint8_t {
  kModeDisabled = 0,  ///< H-bridge braked to ground (INA = INB = 0), duty 0
  kModeDamping = 1,   ///< tau = -kd qd (safe state); q_des, qd_des, kp, tau_ff ignored
  kModeActive = 2,    ///< tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff
};

/// One joint's set-point from the controller (output-shaft quantities, SI units).
struct ServoCommand {
  uint8_t mode;  ///< a ServoMode value; anything else is rejected as invalid input
  float q_des;   ///< desired joint angle (rad), clamped into the joint limits
  float qd_des;  ///< desired joint velocity (rad/s)
  float kp;      ///< position gain (N m/rad), >= 0
  float kd;      ///< velocity gain (N m s/rad), >= 0; also the damping-mode gain
  float tau_ff;  ///< feed-forward torque (N m)
};

/// One joint's safety envelope (output shaft).
struct JointLimits {
  float q_min_rad;         ///< lower joint limit (rad); q_des is clamped to it
  float q_max_rad;         ///< upper joint limit (rad), >= q_min_rad
  float tau_max_Nm;        ///< |torque| limit (N m), >= 0
  float duty_max;          ///< |duty| limit, in [0, 1]
  float limit_margin_rad;  ///< active mode falls back to damping once q is this far past a limit
};

/// Bits of ServoOutput::flags.
enum ServoFlag : uint8_t {
  kFlagTorqueClamped = 1u << 0,  ///< |tau| was limited to tau_max_Nm
  kFlagDutySaturated = 1u << 1,  ///< |duty| was limited by duty_max or the motor voltage limit
  kFlagPositionLimit = 1u << 2,  ///< q is beyond [q_min, q_max] by more than limit_margin_rad
  kFlagInvalidInput = 1u << 3,   ///< NaN/inf or out-of-domain input; output is duty 0 (a fault)
};

/// What the servo asks of the H-bridge this tick.
struct ServoOutput {
  float voltage_V;   ///< terminal voltage the duty produces at this bus voltage (V), duty * bus
  float duty;        ///< signed H-bridge duty in [-duty_max, duty_max]; sign = direction
  float tau_cmd_Nm;  ///< servo torque after the torque clamp, before voltage saturation (N m)
  uint8_t flags;     ///< ServoFlag bits
};

/// Encoder resolution at the output shaft.
struct EncoderConfig {
  float counts_per_rev;  ///< counts per output revolution as counted (4x quadrature: 1993.6)
};

/// Radians per count; 0 if counts_per_rev is not positive and finite. The firmware computes it
/// once per Config (a soft-float division is ~500 CPU cycles).
inline float rad_per_count(const EncoderConfig& cfg) {
  if (!is_positive_finite(cfg.counts_per_rev)) return 0.0f;
  return 2.0f * kPi / cfg.counts_per_rev;
}

/// Joint angle (rad) of an encoder count, given rad_per_count(cfg).
inline float counts_to_rad_scaled(int32_t counts, float rad_per_count_v) {
  // float holds integers exactly up to 2^24 counts, i.e. ~8400 output turns: far beyond the legs.
  return static_cast<float>(counts) * rad_per_count_v;
}

/// Joint angle (rad) of an encoder count; 0 if counts_per_rev is not positive and finite.
inline float counts_to_rad(int32_t counts, const EncoderConfig& cfg) {
  return counts_to_rad_scaled(counts, rad_per_count(cfg));
}

/// The motor and bus constants of one servo tick, derived once: the firmware computes them when a
/// Config arrives or the bus voltage changes (not per joint and cycle), the simulation per call.
/// Every field is the very value the original per-call expressions computed (same operations in
/// the same order), so servo_update's results are bit-identical to computing them inline; what
/// moves out of the per-joint path is the validation, two products and the voltage-limit division
/// (a soft-float division is ~500 CPU cycles on the AVR).
struct MotorDrive {
  float back_emf_V_per_radps;  ///< k_e N: back-EMF per output rad/s (V s/rad)
  float kt_n_Nm_per_A;         ///< k_t N: output torque per ampere (N m/A)
  float resistance_ohm;        ///< R
  float bus_V;                 ///< bus voltage (V)
  float duty_voltage_limit;    ///< voltage_limit_V / bus
  uint8_t valid;               ///< motor_params_valid and bus > 0, finite
};

/// MotorDrive of motor at bus_voltage_V; valid = 0 (and every field 0) if either is unusable.
inline MotorDrive motor_drive(const MotorParams& motor, float bus_voltage_V) {
  MotorDrive d = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0u};
  // A zero bus voltage would divide by zero; a negative one is a wiring or sensing fault.
  if (!motor_params_valid(motor) || !is_positive_finite(bus_voltage_V)) return d;
  d.back_emf_V_per_radps = motor.back_emf_constant_Vs_per_rad * motor.gear_ratio;
  d.kt_n_Nm_per_A = motor.torque_constant_Nm_per_A * motor.gear_ratio;
  d.resistance_ohm = motor.resistance_ohm;
  d.bus_V = bus_voltage_V;
  d.duty_voltage_limit = motor.voltage_limit_V / bus_voltage_V;
  d.valid = 1u;
  return d;
}

namespace detail {

/// True if the command's mode and numbers and the measurement are usable.
inline bool servo_command_valid(const ServoCommand& cmd, float q_meas, float qd_meas) {
  if (cmd.mode != kModeDisabled && cmd.mode != kModeDamping && cmd.mode != kModeActive) {
    return false;
  }
  if (!is_finite(cmd.q_des) || !is_finite(cmd.qd_des) || !is_finite(cmd.kp) || !is_finite(cmd.kd) ||
      !is_finite(cmd.tau_ff) || !is_finite(q_meas) || !is_finite(qd_meas)) {
    return false;
  }
  // Negative gains destabilise the joint: a corrupted or mis-signed command, never intended.
  return !is_negative(cmd.kp) && !is_negative(cmd.kd);
}

/// True if the joint limits are finite and consistent.
inline bool joint_limits_valid(const JointLimits& lim) {
  if (!is_finite(lim.q_min_rad) || !is_finite(lim.q_max_rad) || !is_finite(lim.tau_max_Nm) ||
      !is_finite(lim.limit_margin_rad) || !is_finite(lim.duty_max)) {
    return false;
  }
  return !(lim.q_min_rad > lim.q_max_rad) && !is_negative(lim.tau_max_Nm) &&
         !is_negative(lim.limit_margin_rad) && !is_negative(lim.duty_max) && !(lim.duty_max > 1.0f);
}

/// True if the command, measurement, limits, motor and bus are all usable this tick.
inline bool servo_inputs_valid(const ServoCommand& cmd, float q_meas, float qd_meas,
                               const JointLimits& lim, const MotorParams& motor,
                               float bus_voltage_V) {
  return servo_command_valid(cmd, q_meas, qd_meas) && joint_limits_valid(lim) &&
         motor_drive(motor, bus_voltage_V).valid;
}

}  // namespace detail

/// One servo tick for one joint: command + measured q (rad), qd (rad/s) + bus voltage (V) to duty.
///
/// Active: q_des is clamped into the limits, tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff,
/// |tau| <= tau_max; damping: tau = -kd qd, |tau| <= tau_max. Then V = torque_to_voltage(tau, qd)
/// compensates the back-EMF with the measured velocity (eq. 12), and duty = V / bus is limited to
/// min(duty_max, voltage_limit_V / bus).
/// Disabled: duty 0. The VNH5019 with INA = INB = 0 brakes the winding to ground, so the shorted
/// motor still brakes with its back-EMF damping; in simulation, V = 0 is exactly that state.
/// Any NaN/inf (or negative gain, unknown mode, invalid limits/motor, bus <= 0): duty 0 and
/// kFlagInvalidInput; the firmware latches that as a fault. Active with q beyond a limit by more
/// than limit_margin_rad: runs as damping and sets kFlagPositionLimit (the flag is reported in
/// every mode).
inline ServoOutput servo_update(const ServoCommand& cmd, float q_meas, float qd_meas,
                                const JointLimits& lim, const MotorDrive& drive) {
  ServoOutput out = {0.0f, 0.0f, 0.0f, 0u};
  if (!drive.valid || !detail::servo_command_valid(cmd, q_meas, qd_meas) ||
      !detail::joint_limits_valid(lim)) {
    out.flags = kFlagInvalidInput;
    return out;
  }

  uint8_t mode = cmd.mode;
  if (q_meas < lim.q_min_rad - lim.limit_margin_rad ||
      q_meas > lim.q_max_rad + lim.limit_margin_rad) {
    out.flags |= kFlagPositionLimit;
    // Pushing further against a hard stop (or a miscounted encoder) is worse than going limp.
    if (mode == kModeActive) mode = kModeDamping;
  }
  if (mode == kModeDisabled) return out;

  float tau_Nm;
  if (mode == kModeActive) {
    const float q_des = clamp_f(cmd.q_des, lim.q_min_rad, lim.q_max_rad);
    tau_Nm = cmd.kp * (q_des - q_meas) + cmd.kd * (cmd.qd_des - qd_meas) + cmd.tau_ff;
  } else {
    tau_Nm = -cmd.kd * qd_meas;
  }
  // Huge finite gains can still overflow to inf or NaN (inf - inf): fail safe, don't guess.
  if (!is_finite(tau_Nm)) {
    out.flags |= kFlagInvalidInput;
    return out;
  }
  if (abs_f(tau_Nm) > lim.tau_max_Nm) {
    tau_Nm = tau_Nm > 0.0f ? lim.tau_max_Nm : -lim.tau_max_Nm;
    out.flags |= kFlagTorqueClamped;
  }

  // torque_to_voltage (eq. 12), the same expression with its products from the MotorDrive.
  const float voltage_V =
      drive.back_emf_V_per_radps * qd_meas + drive.resistance_ohm * tau_Nm / drive.kt_n_Nm_per_A;
  const float duty_limit = min_f(lim.duty_max, drive.duty_voltage_limit);
  float duty = voltage_V / drive.bus_V;
  if (!is_finite(duty)) {  // only if qd_meas is absurdly large; fail safe rather than saturate
    out.flags |= kFlagInvalidInput;
    return out;
  }
  if (abs_f(duty) > duty_limit) {
    duty = duty > 0.0f ? duty_limit : -duty_limit;
    out.flags |= kFlagDutySaturated;
  }
  out.duty = duty;
  out.voltage_V = duty * drive.bus_V;
  out.tau_cmd_Nm = tau_Nm;
  return out;
}

/// servo_update with the MotorDrive derived from motor and bus_voltage_V in the same call (the
/// simulation's form; identical results).
inline ServoOutput servo_update(const ServoCommand& cmd, float q_meas, float qd_meas,
                                const JointLimits& lim, const MotorParams& motor,
                                float bus_voltage_V) {
  return servo_update(cmd, q_meas, qd_meas, lim, motor_drive(motor, bus_voltage_V));
}

}  // namespace servo
}  // namespace stride
