// The cases of the servo exactness check (tests/simavr/servo_exactness_test.cpp), shared by the
// AVR program that computes them on the simulated Mega and the host test that computes them
// again: configurations the firmware derives its integer constants from in float, and a
// deterministic stream of servo and estimator inputs. Freestanding C++11.
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

#include "control/servo/fixed_servo.h"

namespace stride {
namespace exactness {

/// One configuration: what a Config message carries, plus the bus voltage and loop period.
struct Setup {
  servo::JointLimits limits;
  servo::MotorParams motor;
  servo::EncoderConfig encoder;
  servo::VelocityEstimatorParams velocity;
  float bus_V;
  float period_s;
};

const uint8_t kSetups = 6;
const uint8_t kServoCases = 48;
const uint8_t kVelocitySamples = 40;

inline Setup setup(uint8_t i) {
  // goBILDA 5203 71.2:1 (config/robot/stride.yaml) and variants: other buses, encoders, windows.
  Setup s = {{-1.7f, 2.2f, 9.179f, 1.0f, 0.2f},
             {1.3043f, 0.99772f / 71.2f, 1.3271f / 71.2f, 71.2f, 12.0f},
             {1993.6f},
             {100.0f, 10},
             12.0f,
             1e-3f};
  switch (i) {
    case 1:
      s.bus_V = 11.1f;
      s.velocity.window_samples = 5;
      break;
    case 2:
      s.bus_V = 24.0f;
      s.limits.duty_max = 0.95f;
      break;
    case 3:
      s.encoder.counts_per_rev = 4096.0f;
      s.velocity.cutoff_hz = 37.5f;
      break;
    case 4:
      s.motor.gear_ratio = 19.2f;
      s.motor.torque_constant_Nm_per_A = 0.99772f / 71.2f * 1.7f;
      s.limits.tau_max_Nm = 2.5f;
      s.period_s = 2e-3f;
      break;
    case 5:
      s.velocity.cutoff_hz = 0.0f;
      s.velocity.window_samples = 20;
      s.limits.limit_margin_rad = 0.05f;
      break;
    default:
      break;
  }
  return s;
}

/// A small linear congruential generator (Numerical Recipes' constants): the same stream on both.
struct Lcg {
  uint32_t state;
  uint32_t next() {
    state = state * 1664525u + 1013904223u;
    return state;
  }
  int16_t in(int16_t lo, int16_t hi) {
    const uint32_t span = static_cast<uint32_t>(static_cast<int32_t>(hi) - lo + 1);
    return static_cast<int16_t>(lo + static_cast<int32_t>((next() >> 8) % span));
  }
};

/// Servo case k of a stream: command, measured angle (1e-4 rad) and velocity (1e-3 rad/s).
inline void servo_case(Lcg& g, servo::FixedServoCommand& cmd, int16_t& q, int16_t& qd) {
  cmd.mode = static_cast<uint8_t>(g.in(0, 2));
  cmd.q_des_e4 = g.in(-20000, 25000);
  cmd.qd_des_mradps = g.in(-12000, 12000);
  cmd.kp_cNm_per_rad = static_cast<uint16_t>(g.in(0, 6000));
  cmd.kd_mNms_per_rad = static_cast<uint16_t>(g.in(0, 2000));
  cmd.tau_ff_mNm = g.in(-3000, 3000);
  q = g.in(-20000, 25000);
  qd = g.in(-12000, 12000);
}

/// Little-endian byte writer: both sides serialise their results the same way.
struct Writer {
  uint8_t* p;
  uint16_t n;
  void u8(uint8_t v) { p[n++] = v; }
  void i16(int16_t v) {
    const uint16_t u = static_cast<uint16_t>(v);
    u8(static_cast<uint8_t>(u));
    u8(static_cast<uint8_t>(u >> 8));
  }
  void i32(int32_t v) {
    const uint32_t u = static_cast<uint32_t>(v);
    for (uint8_t k = 0; k < 4; ++k) u8(static_cast<uint8_t>(u >> (8 * k)));
  }
};

/// Every result for setup i: the derived constants, the servo outputs and the estimator's.
inline void compute(uint8_t i, Writer& w) {
  const Setup s = setup(i);
  const servo::FixedJointLimits lim = servo::fixed_joint_limits_derive(s.limits, s.encoder);
  const servo::FixedMotorDrive drive = servo::fixed_motor_drive_derive(s.motor, s.bus_V);
  const servo::FixedVelocityParams vel =
      servo::fixed_velocity_derive(s.velocity, s.encoder, s.period_s);
  w.u8(lim.valid);
  w.i32(lim.q_e4_per_count_q16);
  w.i32(lim.counts_limit);
  w.i16(lim.q_min_e4);
  w.i16(lim.q_max_e4);
  w.i16(lim.trip_lo_e4);
  w.i16(lim.trip_hi_e4);
  w.i32(lim.tau_max_uNm);
  w.i16(lim.duty_max_e4);
  w.u8(drive.valid);
  w.i32(drive.emf_uNm_per_mradps_qs);
  w.u8(drive.emf_shift);
  w.i32(drive.duty_e4_per_uNm_q32);
  w.i16(drive.voltage_duty_limit_e4);
  w.u8(vel.valid);
  w.i32(vel.v_per_count_q8);
  w.i32(vel.diff_limit_counts);
  w.i16(vel.alpha_q12);
  w.i32(vel.e4_per_mradps_period_q16);
  Lcg g = {0x5713u + i};
  for (uint8_t k = 0; k < kServoCases; ++k) {
    servo::FixedServoCommand cmd;
    int16_t q, qd;
    servo_case(g, cmd, q, qd);
    const servo::FixedServoOutput out = servo::fixed_servo_update(cmd, q, qd, lim, drive);
    w.i16(out.duty_e4);
    w.i32(out.tau_cmd_uNm);
    w.u8(out.flags);
    w.i16(servo::fixed_extrapolate_q_des(cmd, static_cast<uint8_t>(k % 10), vel));
    w.i16(servo::fixed_counts_to_angle_e4(static_cast<int32_t>(q) - 7000, lim));
  }
  servo::FixedVelocityEstimator est;
  servo::fixed_velocity_reset(est, 0);
  int32_t counts = 0;
  for (uint8_t k = 0; k < kVelocitySamples; ++k) {
    counts += g.in(-12, 12);
    servo::fixed_velocity_update(est, vel, counts, k == 25 ? 2 : 1);
    w.i16(servo::fixed_velocity_mradps(est));
  }
}

/// Bytes compute() writes per setup.
const uint16_t kBytesPerSetup = 1 + 4 + 4 + 2 * 4 + 4 + 2 + 1 + 4 + 1 + 4 + 2 + 1 + 4 + 4 + 2 + 4 +
                                kServoCases * (2 + 4 + 1 + 2 + 2) + kVelocitySamples * 2;

}  // namespace exactness
}  // namespace stride
