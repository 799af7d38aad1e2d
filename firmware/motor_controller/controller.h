// The motor controller's logic without hardware access, freestanding (compiled into the firmware
// and into the host unit tests): applies accepted protocol messages, runs one control cycle
// (velocity estimator -> joint servo -> bridge commands) and fills the telemetry message.
// main.cpp only moves bytes, counts and register values in and out of it.
//
// Uses src/protocol and src/control/servo unchanged: the integer servo and estimator
// (fixed_servo.h) are the very source the simulation runs.
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

#include "control/servo/fixed_servo.h"
#include "control/servo/safety.h"
#include "markers.h"
#include "protocol/protocol.h"
#include "pwm_duty.h"

namespace stride {
namespace firmware {

const uint8_t kJoints = protocol::kNumJoints;
/// Control rate (build option STRIDE_FW_CONTROL_HZ, a divisor of 1000). 1 kHz with the integer
/// servo: the budget measured in simavr is in docs/firmware.md, "CPU budget".
#ifndef STRIDE_FW_CONTROL_HZ
#define STRIDE_FW_CONTROL_HZ 1000
#endif
const uint16_t kControlHz = STRIDE_FW_CONTROL_HZ;
static_assert(1000 % STRIDE_FW_CONTROL_HZ == 0, "control rate must divide 1 kHz");
/// Millisecond ticks per control cycle.
const uint8_t kTicksPerCycle = static_cast<uint8_t>(1000 / STRIDE_FW_CONTROL_HZ);
const float kControlPeriodS = 1.0f / static_cast<float>(kControlHz);
/// Telemetry rate (build option STRIDE_FW_LINK_HZ, a divisor of the control rate): one frame
/// every kCyclesPerTelemetry cycles. The host sends its commands at this rate too; between two,
/// the servo extrapolates q_des with qd_des (fixed_extrapolate_q_des). 500 Hz by default: 88 % of
/// 2 ms measured in simavr with twice the walk's mean encoder rate, no overrun; the walk needs it
/// (at 250 Hz the simulated walk draws 44 % more power); 1 kHz overruns (docs/firmware.md, "CPU
/// budget").
#ifndef STRIDE_FW_LINK_HZ
#define STRIDE_FW_LINK_HZ 500
#endif
static_assert(STRIDE_FW_CONTROL_HZ % STRIDE_FW_LINK_HZ == 0, "link rate must divide control rate");
const uint8_t kCyclesPerTelemetry = static_cast<uint8_t>(STRIDE_FW_CONTROL_HZ / STRIDE_FW_LINK_HZ);
/// Bus voltage the servo assumes when it is not measured (config/robot/stride.yaml: 12 V).
const float kNominalBusVoltageV = 12.0f;
/// Below this the VNH5019 (5.5 V minimum) and the servo's voltage model are not trustworthy.
const float kBusUndervoltageV = 6.0f;
/// goBILDA 5203 71.2:1, 4x decoding.
const float kDefaultCountsPerRev = 1993.6f;

/// The applied configuration: SI units (a validated protocol::ConfigMsg) and what the integer
/// servo derives from them once (not per cycle: the derivation is float work).
struct ControllerConfig {
  uint16_t watchdog_timeout_ms;
  uint8_t encoder_invert_mask;
  uint8_t motor_invert_mask;
  servo::VelocityEstimatorParams velocity;
  servo::EncoderConfig encoder;
  servo::MotorParams motor;
  servo::JointLimits limits[kJoints];
  servo::FixedVelocityParams fixed_velocity;
  servo::FixedJointLimits fixed_limits[kJoints];
};

/// Derives the integer servo's constants of c; false if any does not fit (config rejected).
inline bool config_derive(ControllerConfig& c) {
  c.fixed_velocity = servo::fixed_velocity_derive(c.velocity, c.encoder, kControlPeriodS);
  bool ok = c.fixed_velocity.valid != 0;
  for (uint8_t j = 0; j < kJoints; ++j) {
    c.fixed_limits[j] = servo::fixed_joint_limits_derive(c.limits[j], c.encoder);
    ok = ok && c.fixed_limits[j].valid;
  }
  return ok && servo::fixed_motor_drive_derive(c.motor, kNominalBusVoltageV).valid;
}

/// Power-on configuration: valid for the servo's validators but with zero torque and duty limits,
/// so nothing can move before the host has sent its Config (Arm is refused until then anyway).
inline ControllerConfig default_config() {
  ControllerConfig c;
  c.watchdog_timeout_ms = servo::kDefaultWatchdogTimeoutMs;
  c.encoder_invert_mask = 0;
  c.motor_invert_mask = 0;
  c.velocity.cutoff_hz = 100.0f;
  c.velocity.window_samples = 8;  // 8 ms at 1 kHz: one count is 0.39 rad/s
  c.encoder.counts_per_rev = kDefaultCountsPerRev;
  // goBILDA 5203 71.2:1 at 12 V (config/robot/stride.yaml).
  c.motor.resistance_ohm = 1.3043f;
  c.motor.torque_constant_Nm_per_A = 0.99772f / 71.2f;
  c.motor.back_emf_constant_Vs_per_rad = 1.3271f / 71.2f;
  c.motor.gear_ratio = 71.2f;
  c.motor.voltage_limit_V = 12.0f;
  for (uint8_t j = 0; j < kJoints; ++j) {
    c.limits[j].q_min_rad = -1.7f;
    c.limits[j].q_max_rad = 1.7f;
    c.limits[j].tau_max_Nm = 0.0f;
    c.limits[j].duty_max = 0.0f;
    c.limits[j].limit_margin_rad = 0.2f;
  }
  config_derive(c);
  return c;
}

/// Converts and range-checks a Config with the servo's own validators; false if rejected.
inline bool config_from_msg(const protocol::ConfigMsg& m, ControllerConfig& out) {
  ControllerConfig c;
  c.watchdog_timeout_ms = m.watchdog_timeout_ms;
  c.encoder_invert_mask = m.encoder_invert_mask;
  c.motor_invert_mask = m.motor_invert_mask;
  c.velocity.cutoff_hz = m.velocity_cutoff_hz;
  c.velocity.window_samples = m.velocity_window_samples;
  c.encoder.counts_per_rev = m.encoder_counts_per_rev;
  c.motor.resistance_ohm = m.motor.resistance_ohm;
  c.motor.torque_constant_Nm_per_A = m.motor.torque_constant_Nm_per_A;
  c.motor.back_emf_constant_Vs_per_rad = m.motor.back_emf_constant_Vs_per_rad;
  c.motor.gear_ratio = m.motor.gear_ratio;
  c.motor.voltage_limit_V = m.motor.voltage_limit_V;
  if (!protocol::config_valid(m)) return false;
  if (c.velocity.window_samples == 0 || c.velocity.window_samples >= servo::kVelocityWindowMax) {
    return false;
  }
  if (!(c.encoder.counts_per_rev > 0.0f) || !(c.velocity.cutoff_hz >= 0.0f)) return false;
  // A disabled command with zero measurements: servo_inputs_valid then judges exactly the limits,
  // the motor and the bus, as servo_update will every cycle.
  const servo::ServoCommand probe = {servo::kModeDisabled, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  for (uint8_t j = 0; j < kJoints; ++j) {
    const protocol::JointLimitsMsg& l = m.joint[j];
    c.limits[j].q_min_rad = l.q_min_rad;
    c.limits[j].q_max_rad = l.q_max_rad;
    c.limits[j].tau_max_Nm = l.tau_max_Nm;
    c.limits[j].duty_max = l.duty_max;
    c.limits[j].limit_margin_rad = l.limit_margin_rad;
    if (!servo::detail::servo_inputs_valid(probe, 0.0f, 0.0f, c.limits[j], c.motor,
                                           kNominalBusVoltageV)) {
      return false;
    }
  }
  if (!config_derive(c)) return false;
  out = c;
  return true;
}

struct Controller {
  ControllerConfig config;
  servo::Safety safety;
  uint8_t configured;   ///< a valid Config was applied since reset
  uint8_t zeroed_mask;  ///< joints zeroed since reset
  uint8_t config_rejected;
  int32_t offset_counts[kJoints];  ///< SetZero offsets (signed-count domain), RAM only
  servo::FixedServoCommand command[kJoints];
  uint8_t command_age;  ///< control cycles since the command arrived (q_des extrapolation)
  servo::FixedVelocityEstimator estimator[kJoints];
  uint8_t estimator_reset[kJoints];  ///< restart the estimator at the next sample
  uint16_t last_seq_received;
  // Outputs of the last cycle, for telemetry.
  int32_t raw_counts[kJoints];
  int16_t velocity_mradps[kJoints];
  BridgeCommand bridge[kJoints];
  uint16_t joint_flags;
  uint16_t cycle_status;  ///< non-latched status bits of the last cycle
  float bus_voltage_V;    ///< NaN = not measured
  // Derived once per Config and whenever the measured bus moves by more than kBusRederiveFraction
  // (float work, ~2 000 CPU cycles): docs/firmware.md "CPU budget".
  servo::FixedMotorDrive drive;
  float drive_bus_V;    ///< bus voltage the drive was derived for
  uint8_t drive_stale;  ///< 1: derive the drive at the next cycle
};

/// A measured bus voltage re-derives the drive once it is this far (relative) from the one the
/// drive was derived for: the duty is then at most 1 % off (ADC noise must not cost a float
/// derivation every cycle).
const float kBusRederiveFraction = 0.01f;

/// Re-derives what depends on the configuration.
inline void controller_derive(Controller& c) { c.drive_stale = 1; }

inline void command_disabled(Controller& c) {
  for (uint8_t j = 0; j < kJoints; ++j) {
    const servo::FixedServoCommand off = {servo::kModeDisabled, 0, 0, 0, 0, 0};
    c.command[j] = off;
  }
}

inline void controller_init(Controller& c) {
  __builtin_memset(&c, 0, sizeof c);
  c.config = default_config();
  servo::safety_init(c.safety);
  command_disabled(c);
  const BridgeCommand brake = {kPwmPeriodClocks, 0};
  for (uint8_t j = 0; j < kJoints; ++j) {
    c.estimator_reset[j] = 1;
    c.bridge[j] = brake;
  }
  c.bus_voltage_V = protocol::nan_f();
  controller_derive(c);
}

/// Encoder counts of joint j in the joint's direction (encoder inversion applied, no offset).
inline int32_t signed_counts(const Controller& c, uint8_t j, int32_t raw) {
  return (c.config.encoder_invert_mask >> j) & 1u ? -raw : raw;
}

/// An accepted frame at control tick now_ms; the raw counts are the latest encoder readings (for
/// SetZero).
inline void controller_handle(Controller& c, const protocol::Message& msg, uint32_t now_ms,
                              const int32_t raw_counts[kJoints]) {
  c.last_seq_received = msg.seq;
  switch (msg.type) {
    case protocol::kMsgJointCommand: {
      // The wire's fixed-point fields are the integer servo's units: copied, not converted.
      const protocol::JointCommandMsg& m = msg.body.joint_command;
      for (uint8_t j = 0; j < kJoints; ++j) {
        servo::FixedServoCommand& s = c.command[j];
        const protocol::JointSetpointMsg& w = m.joint[j];
        s.mode = m.mode;
        s.q_des_e4 = w.q_des_100urad;
        s.qd_des_mradps = w.qd_des_mradps;
        s.kp_cNm_per_rad = w.kp_cNm_per_rad;
        s.kd_mNms_per_rad = w.kd_mNms_per_rad;
        s.tau_ff_mNm = w.tau_ff_mNm;
      }
      c.command_age = 0;
      servo::safety_command(c.safety, now_ms);
      break;
    }
    case protocol::kMsgSetZero: {
      // Refused while armed: a position jump under a running PD loop is a step command.
      if (c.safety.armed) break;
      const protocol::SetZeroMsg& z = msg.body.set_zero;
      const float counts_per_rad = c.config.encoder.counts_per_rev / (2.0f * servo::kPi);
      for (uint8_t j = 0; j < kJoints; ++j) {
        if (!((z.joint_mask >> j) & 1u)) continue;
        const float angle = protocol::from_i16(z.angle_100urad[j], protocol::kAngleLsb);
        const float f = angle * counts_per_rad;
        const int32_t angle_counts = static_cast<int32_t>(f < 0.0f ? f - 0.5f : f + 0.5f);
        c.offset_counts[j] = signed_counts(c, j, raw_counts[j]) - angle_counts;
        c.zeroed_mask = static_cast<uint8_t>(c.zeroed_mask | (1u << j));
        c.estimator_reset[j] = 1;
      }
      break;
    }
    case protocol::kMsgConfig: {
      ControllerConfig cfg;
      // Refused while armed: limits and gains must not change under a moving robot.
      if (c.safety.armed || !config_from_msg(msg.body.config, cfg)) {
        c.config_rejected = 1;
        break;
      }
      c.config = cfg;
      controller_derive(c);
      c.configured = 1;
      c.config_rejected = 0;
      c.safety.timeout_ms = cfg.watchdog_timeout_ms;
      for (uint8_t j = 0; j < kJoints; ++j) c.estimator_reset[j] = 1;
      break;
    }
    case protocol::kMsgArm: {
      const bool permitted = c.configured && c.zeroed_mask == 0x0Fu;
      if (servo::safety_arm(c.safety, now_ms, permitted)) command_disabled(c);
      break;
    }
    case protocol::kMsgDisarm:
      servo::safety_disarm(c.safety);
      command_disabled(c);
      break;
    default:  // Heartbeat, and Telemetry (not meant for the firmware): only last_seq
      break;
  }
}

/// One control cycle at tick now_ms: raw encoder counts sampled periods control periods after the
/// previous cycle's (1 unless a cycle overran), bus voltage (NaN if not measured). Leaves the
/// bridge commands in c.bridge.
__attribute__((noinline)) inline void controller_cycle(Controller& c,
                                                       const int32_t raw_counts[kJoints],
                                                       uint32_t now_ms, uint8_t periods,
                                                       float bus_voltage_V) {
  c.bus_voltage_V = bus_voltage_V;
  uint16_t status = 0;
  float bus = kNominalBusVoltageV;
  if (protocol::finite_f(bus_voltage_V)) {
    bus = bus_voltage_V;
    if (bus_voltage_V < kBusUndervoltageV) {
      status |= protocol::kStatusBusUndervoltage;
      servo::safety_fault(c.safety, servo::kFaultUndervoltage);
    }
  }
  servo::safety_tick(c.safety, now_ms);
  // Unmeasured, the bus is the nominal constant: no float comparison per cycle.
  if (c.drive_stale || (protocol::finite_f(bus_voltage_V) &&
                        servo::abs_f(bus - c.drive_bus_V) > kBusRederiveFraction * c.drive_bus_V)) {
    c.drive = servo::fixed_motor_drive_derive(c.config.motor, bus);
    c.drive_bus_V = bus;
    c.drive_stale = 0;
  }

  int16_t duty[kJoints];
  uint16_t joint_flags = 0;
  uint8_t any_flags = 0;
  // Loop invariants hoisted (the safety state changes only after the loop) and the masks walked
  // bit by bit: a variable shift by j costs the AVR a loop per use.
  const bool enabled = servo::safety_enabled(c.safety);
  const uint8_t age = c.command_age;
  uint8_t enc_invert = c.config.encoder_invert_mask;
  uint8_t mot_invert = c.config.motor_invert_mask;
  for (uint8_t j = 0; j < kJoints; ++j) {
    const int32_t raw = raw_counts[j];
    c.raw_counts[j] = raw;
    const int32_t counts = ((enc_invert & 1u) ? -raw : raw) - c.offset_counts[j];
    enc_invert = static_cast<uint8_t>(enc_invert >> 1);
    const servo::FixedJointLimits& lim = c.config.fixed_limits[j];
    const int16_t q = servo::fixed_counts_to_angle_e4(counts, lim);
    if (c.estimator_reset[j]) {
      servo::fixed_velocity_reset(c.estimator[j], counts);
      c.estimator_reset[j] = 0;
    } else {
      STRIDE_FW_MARK_BEGIN(kMarkEstimator);
      servo::fixed_velocity_update(c.estimator[j], c.config.fixed_velocity, counts, periods);
      STRIDE_FW_MARK_END(kMarkEstimator);
    }
    const int16_t qd = servo::fixed_velocity_mradps(c.estimator[j]);
    c.velocity_mradps[j] = qd;
    // Disarmed, the servo still runs in disabled mode: its position-limit flag is reported.
    static const servo::FixedServoCommand kOff = {servo::kModeDisabled, 0, 0, 0, 0, 0};
    servo::FixedServoCommand cmd = enabled ? c.command[j] : kOff;
    if (age != 0 && cmd.qd_des_mradps != 0) {
      cmd.q_des_e4 = servo::fixed_extrapolate_q_des(cmd, age, c.config.fixed_velocity);
    }
    STRIDE_FW_MARK_BEGIN(kMarkServo);
    const servo::FixedServoOutput out = servo::fixed_servo_update(cmd, q, qd, lim, c.drive);
    STRIDE_FW_MARK_END(kMarkServo);
    // Joint j's four flag bits end in bits 4j..4j+3 after the four iterations.
    joint_flags = static_cast<uint16_t>((joint_flags >> 4) |
                                        (static_cast<uint16_t>(out.flags & 0x0Fu) << 12));
    any_flags = static_cast<uint8_t>(any_flags | out.flags);
    duty[j] = (mot_invert & 1u) ? static_cast<int16_t>(-out.duty_e4) : out.duty_e4;
    mot_invert = static_cast<uint8_t>(mot_invert >> 1);
  }
  if (any_flags & servo::kFlagPositionLimit) status |= protocol::kStatusPositionLimit;
  const bool invalid = (any_flags & servo::kFlagInvalidInput) != 0;
  if (invalid) servo::safety_fault(c.safety, servo::kFaultInvalidCommand);
  // Decided after all four joints: a fault in any joint stops all of them in this same cycle.
  const bool drive = servo::safety_enabled(c.safety);
  for (uint8_t j = 0; j < kJoints; ++j) c.bridge[j] = bridge_from_duty_e4(drive ? duty[j] : 0);
  c.joint_flags = joint_flags;
  c.cycle_status = status;
  const uint16_t new_age = static_cast<uint16_t>(age + periods);
  c.command_age = static_cast<uint8_t>(new_age > 255u ? 255u : new_age);
}

/// Telemetry of the last cycle; extra_status: bits only main.cpp knows (loop overrun, RX
/// overflow). Filled in fixed point directly (not through protocol::TelemetrySi): the duty is an
/// exact integer high time and float work costs the AVR ~100-500 cycles per operation.
inline void controller_telemetry(const Controller& c, uint16_t loop_time_us, uint16_t rx_rejected,
                                 uint16_t extra_status, protocol::TelemetryMsg& out) {
  for (uint8_t j = 0; j < kJoints; ++j) {
    out.encoder_counts[j] = c.raw_counts[j];
    out.velocity_mradps[j] = c.velocity_mradps[j];
    out.duty_e4[j] = duty_e4(c.bridge[j]);
  }
  if (protocol::finite_f(c.bus_voltage_V)) {
    uint8_t flags = 0;
    out.bus_voltage_mV = protocol::to_u16(c.bus_voltage_V, protocol::kVoltageScale,
                                          protocol::kInvalidU16 - 1u, flags);
  } else {
    out.bus_voltage_mV = protocol::kInvalidU16;
  }
  uint16_t status = static_cast<uint16_t>(c.cycle_status | extra_status | c.safety.fault);
  if (servo::safety_enabled(c.safety)) status |= protocol::kStatusArmed;
  if (c.configured) status |= protocol::kStatusConfigured;
  if (c.zeroed_mask == 0x0Fu) status |= protocol::kStatusZeroed;
  if (c.safety.fault) status |= protocol::kStatusFaultLatched;
  if (c.config_rejected) status |= protocol::kStatusConfigRejected;
  out.status = status;
  out.joint_flags = c.joint_flags;
  out.last_seq_received = c.last_seq_received;
  out.loop_time_us = loop_time_us;
  out.rx_rejected = rx_rejected;
}

}  // namespace firmware
}  // namespace stride
