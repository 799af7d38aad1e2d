// The joint servo and the encoder velocity estimator in integer arithmetic: what the Arduino Mega
// runs at 1 kHz, and what the simulation runs in its place, from this one source.
//
// Why integers: on the Mega a soft-float multiply costs 162 CPU cycles, a division 513, and the
// float servo + estimator (joint_servo.h, velocity_estimator.h) ~5 500 cycles per joint, so four
// joints could not run at 1 kHz (16 000 cycles per millisecond, half of them taken by the UART at
// 1 kHz). This path costs about a sixth of that (docs/firmware.md, "CPU budget"). The float
// functions stay as the reference model this one is tested against (tests/servo).
//
// The same law as servo_update() (paper eq. 12):
//   active:  tau = kp (clamp(q_des, q_min, q_max) - q) + kd (qd_des - qd) + tau_ff, |tau| <=
//   tau_max damping: tau = -kd qd, |tau| <= tau_max duty = (k_e N qd + R tau / (k_t N)) / V_bus = R
//   / (k_t N V_bus) * (tau + B qd), B = k_t N k_e N / R |duty| <= min(duty_max, V_limit / V_bus)
// evaluated in the wire protocol's fixed-point units, so a command is used exactly as it arrives:
//   angle 1e-4 rad (int16, +-3.2767 rad)      velocity 1e-3 rad/s (int16, +-32.767 rad/s)
//   kp 0.01 N m/rad (uint16)  kd 0.001 N m s/rad (uint16)  tau_ff 1e-3 N m (int16)
//   torque inside 1e-6 N m (int32)            duty 1e-4 (int16, +-10000 = +-1)
// kp * angle and kd * velocity are then 16 x 16 -> 32-bit products in 1e-6 N m with no scaling.
//
// Saturation instead of overflow, each documented where it happens: angles and the position error
// at +-3.2767 rad, velocities and the velocity error at +-32.767 rad/s (the 5203 gearmotor's
// no-load speed is 8.8 rad/s), the torque sum at +-2^31 - 1 (far beyond any tau_max, so the
// clamp gives the exact result). Constants that depend on the configuration are derived once, in
// float, by fixed_*_derive() (config time, not per cycle); a configuration whose constants do not
// fit the integer ranges is reported invalid rather than silently degraded.
//
// Freestanding (see motor_model.h): C++11 subset, no std::, no heap, no exceptions.
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

#include "control/servo/joint_servo.h"
#include "control/servo/velocity_estimator.h"

namespace stride {
namespace servo {

/// Largest magnitude of the int16 fixed-point angles and velocities (rad 1e-4, rad/s 1e-3).
const int16_t kFixedMax16 = 32767;
/// Duty 1.0 in duty units (1e-4).
const int16_t kFixedDutyOne = 10000;
/// Largest torque limit the integer servo accepts (N m): |tau| in 1e-6 N m must stay < 2^30.
const float kFixedTauMaxLimitNm = 1000.0f;

// ---- Small integer helpers (each a few AVR instructions) --------------------------------------

/// x limited to [-lim, lim] (lim >= 0).
inline int32_t sat_i32(int32_t x, int32_t lim) { return x > lim ? lim : (x < -lim ? -lim : x); }

/// a + b, saturated at the int32 range instead of wrapping.
inline int32_t sat_add_i32(int32_t a, int32_t b) {
  int32_t s;
  if (__builtin_add_overflow(a, b, &s)) return a > 0 ? INT32_MAX : INT32_MIN;
  return s;
}

/// round(a * k / 2^32) for |a|, |k| < 2^31. The high word is taken by bytes: avr-gcc 5.4 turns a
/// 64-bit `>> 32` into a bit-by-bit library loop (~300 CPU cycles); both targets are little-endian.
inline int32_t mul_q32_round(int32_t a, int32_t k) {
  const int64_t p = static_cast<int64_t>(a) * k + (static_cast<int64_t>(1) << 31);
  int32_t hi;
  __builtin_memcpy(&hi, reinterpret_cast<const unsigned char*>(&p) + 4, sizeof hi);
  return hi;
}

/// round(x) for finite x with |x| < 2^31 (half away from zero); the derive functions use it.
inline int32_t round_to_i32(float x) {
  return static_cast<int32_t>(x < 0.0f ? x - 0.5f : x + 0.5f);
}

// ---- Command, limits, drive -------------------------------------------------------------------

/// One joint's set-point in the integer domain: the wire protocol's JointSetpoint fields.
struct FixedServoCommand {
  uint8_t mode;              ///< a ServoMode value; anything else is rejected as invalid input
  int16_t q_des_e4;          ///< desired angle (1e-4 rad), clamped into the joint limits
  int16_t qd_des_mradps;     ///< desired velocity (1e-3 rad/s)
  uint16_t kp_cNm_per_rad;   ///< position gain (0.01 N m/rad)
  uint16_t kd_mNms_per_rad;  ///< velocity gain (0.001 N m s/rad), also the damping-mode gain
  int16_t tau_ff_mNm;        ///< feed-forward torque (1e-3 N m)
};

/// One joint's envelope and encoder scale in the integer domain (fixed_joint_limits_derive).
struct FixedJointLimits {
  int32_t q_e4_per_count_q16;  ///< angle units per encoder count, x 2^16
  int32_t counts_limit;        ///< |counts| above this reads as the angle saturation (+-3.2767 rad)
  int16_t q_min_e4;            ///< lower joint limit (1e-4 rad); q_des is clamped to it
  int16_t q_max_e4;            ///< upper joint limit (1e-4 rad)
  int16_t trip_lo_e4;          ///< q below this: position-limit fallback (q_min - margin)
  int16_t trip_hi_e4;          ///< q above this: position-limit fallback (q_max + margin)
  int32_t tau_max_uNm;         ///< |torque| limit (1e-6 N m)
  int16_t duty_max_e4;         ///< |duty| limit of this joint (1e-4)
  uint8_t valid;               ///< 0: the SI limits or encoder were unusable or do not fit
};

/// The motor and bus constants of one tick in the integer domain (fixed_motor_drive_derive).
struct FixedMotorDrive {
  int32_t emf_uNm_per_mradps_qs;  ///< back-EMF damping B (1e-6 N m per 1e-3 rad/s) x 2^emf_shift
  uint8_t emf_shift;              ///< fraction bits of emf_uNm_per_mradps_qs
  int32_t duty_e4_per_uNm_q32;    ///< R / (k_t N V_bus) in duty units per 1e-6 N m, x 2^32
  int16_t voltage_duty_limit_e4;  ///< V_limit / V_bus (1e-4), at most kFixedDutyOne
  uint8_t valid;                  ///< 0: motor or bus unusable, or the constants do not fit
};

/// What the servo asks of the H-bridge this tick, integer domain.
struct FixedServoOutput {
  int16_t duty_e4;      ///< signed duty (1e-4) in [-limit, limit]; sign = direction
  int32_t tau_cmd_uNm;  ///< servo torque after the torque clamp (1e-6 N m)
  uint8_t flags;        ///< ServoFlag bits
};

/// Angle in 1e-4 rad for a float angle (rad), saturated to +-3.2767 rad; NaN reads as 0.
inline int16_t angle_e4_from_rad(float q_rad) {
  if (!is_finite(q_rad)) return 0;
  const float x = q_rad * 1e4f;
  if (x >= 32767.0f) return kFixedMax16;
  if (x <= -32767.0f) return -kFixedMax16;
  return static_cast<int16_t>(round_to_i32(x));
}

/// Velocity in 1e-3 rad/s for a float velocity (rad/s), saturated to +-32.767 rad/s; NaN reads 0.
inline int16_t velocity_mradps_from_radps(float qd_radps) {
  if (!is_finite(qd_radps)) return 0;
  const float x = qd_radps * 1e3f;
  if (x >= 32767.0f) return kFixedMax16;
  if (x <= -32767.0f) return -kFixedMax16;
  return static_cast<int16_t>(round_to_i32(x));
}

/// The integer limits of one joint; valid = 0 if lim fails joint_limits_valid(), the encoder's
/// counts_per_rev is not positive, a limit is beyond +-3.2767 rad or tau_max beyond
/// kFixedTauMaxLimitNm.
inline FixedJointLimits fixed_joint_limits_derive(const JointLimits& lim,
                                                  const EncoderConfig& enc) {
  FixedJointLimits f = {0, 0, 0, 0, 0, 0, 0, 0, 0u};
  if (!detail::joint_limits_valid(lim) || !is_positive_finite(enc.counts_per_rev)) return f;
  const float max_rad = 3.2767f;
  if (lim.q_min_rad < -max_rad || lim.q_max_rad > max_rad || lim.tau_max_Nm > kFixedTauMaxLimitNm) {
    return f;
  }
  const float e4_per_count = 2.0f * kPi * 1e4f / enc.counts_per_rev;
  const float k = e4_per_count * 65536.0f;
  // counts * k must stay below 2^31; finer than ~16e6 counts/rev (k < 256) would lose precision.
  if (!(k >= 256.0f) || !(k < 2147483647.0f)) return f;
  f.q_e4_per_count_q16 = round_to_i32(k);
  // The last count that reads within 3.2767 rad: up to it, counts * k <= 32767 * 2^16, so the
  // rounding offset still fits.
  f.counts_limit = static_cast<int32_t>(2147418112L / f.q_e4_per_count_q16);
  if (f.counts_limit < 1) return f;
  f.q_min_e4 = angle_e4_from_rad(lim.q_min_rad);
  f.q_max_e4 = angle_e4_from_rad(lim.q_max_rad);
  // Trip points at most one unit inside the saturation: an encoder reading beyond the angle
  // range (saturated at +-32767) always trips.
  // A margin wider than the whole angle range changes nothing more (and must not overflow).
  const float margin_rad = lim.limit_margin_rad < 6.5534f ? lim.limit_margin_rad : 6.5534f;
  const int32_t margin_e4 = round_to_i32(margin_rad * 1e4f);
  const int32_t lo = static_cast<int32_t>(f.q_min_e4) - margin_e4;
  const int32_t hi = static_cast<int32_t>(f.q_max_e4) + margin_e4;
  f.trip_lo_e4 = static_cast<int16_t>(lo < -(kFixedMax16 - 1) ? -(kFixedMax16 - 1) : lo);
  f.trip_hi_e4 = static_cast<int16_t>(hi > kFixedMax16 - 1 ? kFixedMax16 - 1 : hi);
  f.tau_max_uNm = round_to_i32(lim.tau_max_Nm * 1e6f);
  f.duty_max_e4 = static_cast<int16_t>(round_to_i32(lim.duty_max * 1e4f));
  f.valid = 1u;
  return f;
}

/// The integer motor constants at bus_voltage_V (V); valid = 0 if the motor or the bus is
/// unusable (as motor_drive()) or the constants do not fit their integer ranges (B >= 16 N m s/rad,
/// or R / (k_t N V_bus) outside [2.4e-5, 0.5] per N m: not a gearmotor this servo was sized for).
inline FixedMotorDrive fixed_motor_drive_derive(const MotorParams& motor, float bus_voltage_V) {
  FixedMotorDrive f = {0, 0u, 0, 0, 0u};
  const MotorDrive d = motor_drive(motor, bus_voltage_V);
  if (!d.valid) return f;
  // B in (1e-6 N m) per (1e-3 rad/s), with as many fraction bits as keep it below 2^14: then
  // B * qd (|qd| <= 2^15) stays below 2^29.
  float b = d.kt_n_Nm_per_A * d.back_emf_V_per_radps / d.resistance_ohm * 1e3f;
  if (!(b < 16384.0f)) return f;
  uint8_t shift = 0;
  while (shift < 24 && b * 2.0f < 16384.0f) {
    b *= 2.0f;
    ++shift;
  }
  f.emf_uNm_per_mradps_qs = round_to_i32(b);
  f.emf_shift = shift;
  // Duty units per 1e-6 N m: R / (k_t N V_bus) * 1e-6 * 1e4, scaled by 2^32.
  const float k = d.resistance_ohm / (d.kt_n_Nm_per_A * d.bus_V) * 1e-2f * 4294967296.0f;
  if (!(k >= 1024.0f) || !(k < 2147483647.0f)) return f;
  f.duty_e4_per_uNm_q32 = round_to_i32(k);
  const float lim = d.duty_voltage_limit < 1.0f ? d.duty_voltage_limit : 1.0f;
  f.voltage_duty_limit_e4 = static_cast<int16_t>(round_to_i32(lim * 1e4f));
  f.valid = 1u;
  return f;
}

/// Angle (1e-4 rad) of an encoder count, saturated at +-3.2767 rad; rounds to nearest.
inline int16_t fixed_counts_to_angle_e4(int32_t counts, const FixedJointLimits& lim) {
  if (counts > lim.counts_limit) return kFixedMax16;
  if (counts < -lim.counts_limit) return -kFixedMax16;
  const int32_t q = (counts * lim.q_e4_per_count_q16 + 32768) >> 16;
  return static_cast<int16_t>(sat_i32(q, kFixedMax16));
}

/// One servo tick for one joint: command + measured angle q_e4 (1e-4 rad) and velocity
/// qd_mradps (1e-3 rad/s) to a duty. Same behaviour as servo_update() (see its comment): disabled
/// -> duty 0; active beyond a limit by more than the margin -> damping and kFlagPositionLimit;
/// unknown mode or invalid limits/drive -> duty 0 and kFlagInvalidInput.
inline FixedServoOutput fixed_servo_update(const FixedServoCommand& cmd, int16_t q_e4,
                                           int16_t qd_mradps, const FixedJointLimits& lim,
                                           const FixedMotorDrive& drive) {
  FixedServoOutput out = {0, 0, 0u};
  if (!lim.valid || !drive.valid || cmd.mode > kModeActive) {
    out.flags = kFlagInvalidInput;
    return out;
  }
  uint8_t mode = cmd.mode;
  if (q_e4 < lim.trip_lo_e4 || q_e4 > lim.trip_hi_e4) {
    out.flags |= kFlagPositionLimit;
    if (mode == kModeActive) mode = kModeDamping;
  }
  if (mode == kModeDisabled) return out;

  int32_t tau;
  if (mode == kModeActive) {
    const int16_t q_des = cmd.q_des_e4 < lim.q_min_e4
                              ? lim.q_min_e4
                              : (cmd.q_des_e4 > lim.q_max_e4 ? lim.q_max_e4 : cmd.q_des_e4);
    // Errors saturate at the int16 range: 3.2767 rad and 32.767 rad/s.
    const int16_t e =
        static_cast<int16_t>(sat_i32(static_cast<int32_t>(q_des) - q_e4, kFixedMax16));
    const int16_t de = static_cast<int16_t>(
        sat_i32(static_cast<int32_t>(cmd.qd_des_mradps) - qd_mradps, kFixedMax16));
    // 1e-4 rad x 0.01 N m/rad and 1e-3 rad/s x 1e-3 N m s/rad are both 1e-6 N m.
    const int32_t p = static_cast<int32_t>(e) * static_cast<int32_t>(cmd.kp_cNm_per_rad);
    const int32_t d = static_cast<int32_t>(de) * static_cast<int32_t>(cmd.kd_mNms_per_rad);
    tau = sat_add_i32(sat_add_i32(p, d), static_cast<int32_t>(cmd.tau_ff_mNm) * 1000);
  } else {
    const int16_t qd = qd_mradps < -kFixedMax16 ? -kFixedMax16 : qd_mradps;
    tau = -(static_cast<int32_t>(qd) * static_cast<int32_t>(cmd.kd_mNms_per_rad));
  }
  if (tau > lim.tau_max_uNm || tau < -lim.tau_max_uNm) {
    tau = tau > 0 ? lim.tau_max_uNm : -lim.tau_max_uNm;
    out.flags |= kFlagTorqueClamped;
  }
  // Back-EMF compensation as a torque (|.| < 2^29), then duty = K (tau + B qd), rounded.
  const int32_t emf =
      (static_cast<int32_t>(qd_mradps) * drive.emf_uNm_per_mradps_qs) >> drive.emf_shift;
  const int32_t total = tau + emf;
  const int32_t duty = mul_q32_round(total, drive.duty_e4_per_uNm_q32);
  const int16_t limit =
      lim.duty_max_e4 < drive.voltage_duty_limit_e4 ? lim.duty_max_e4 : drive.voltage_duty_limit_e4;
  if (duty > limit || duty < -limit) {
    out.duty_e4 = duty > 0 ? limit : static_cast<int16_t>(-limit);
    out.flags |= kFlagDutySaturated;
  } else {
    out.duty_e4 = static_cast<int16_t>(duty);
  }
  out.tau_cmd_uNm = tau;
  return out;
}

// ---- Velocity estimator ------------------------------------------------------------------------

/// Fraction bits of the estimator's velocity state: 1/8 of 1e-3 rad/s.
const uint8_t kFixedVelocityFracBits = 3;

/// The estimator's constants, integer domain (fixed_velocity_derive).
struct FixedVelocityParams {
  uint8_t window;  ///< difference window W (samples), 1 .. kVelocityWindowMax - 1
  int32_t
      v_per_count_q8;  ///< state units (1/8 mrad/s) per count of difference over W periods, x 2^8
  int32_t
      diff_limit_counts;  ///< |difference| clamp so the raw velocity stays within +-32.767 rad/s
  int16_t alpha_q12;      ///< low-pass coefficient x 2^12; 4096 = no filter
  int32_t e4_per_mradps_period_q16;  ///< angle (1e-4 rad) per 1e-3 rad/s over one period, x 2^16
  uint8_t valid;                     ///< 0: unusable period, encoder or window/velocity scale
};

/// One joint's estimator state; fixed_velocity_reset() before use. The ring holds one count per
/// loop period, always: that keeps the window time fixed (W periods) and the update free of
/// divisions.
struct FixedVelocityEstimator {
  int32_t counts_hist[kVelocityWindowMax];  ///< ring of counts, one per loop period
  uint8_t head;                             ///< index of the newest count
  int32_t raw_q3;                           ///< last raw windowed difference (1/8 mrad/s)
  int32_t filtered_q3;                      ///< filtered estimate (1/8 mrad/s)
};

/// The estimator's constants for a loop period period_s (s) and the encoder; window 0 means 1.
/// Same discretisation as velocity_estimator_update() at a fixed dt: a W-sample backward
/// difference, then the backward-Euler low-pass a = w dt / (1 + w dt), w = 2 pi f_c.
inline FixedVelocityParams fixed_velocity_derive(const VelocityEstimatorParams& p,
                                                 const EncoderConfig& enc, float period_s) {
  FixedVelocityParams f = {0u, 0, 0, 0, 0, 0u};
  if (!is_positive_finite(period_s) || !is_positive_finite(enc.counts_per_rev)) return f;
  uint8_t w = p.window_samples == 0 ? 1 : p.window_samples;
  if (w > kVelocityWindowMax - 1) w = kVelocityWindowMax - 1;
  f.window = w;
  // (2 pi / cpr) rad / (W dt) s, in 1/8 of 1e-3 rad/s, x 2^8.
  const float k =
      2.0f * kPi / enc.counts_per_rev / (static_cast<float>(w) * period_s) * 8000.0f * 256.0f;
  const float full = 32767.0f * 8.0f * 256.0f;  // 32.767 rad/s in the same units
  if (!(k >= 1.0f) || !(k <= full)) return f;   // one count over the window beyond 32.767 rad/s
  f.v_per_count_q8 = round_to_i32(k);
  f.diff_limit_counts = static_cast<int32_t>(full / k);
  // 1e-3 rad/s for one period is period_s * 10 units of 1e-4 rad.
  const float e = period_s * 10.0f * 65536.0f;
  if (!(e < 4096.0f)) return f;
  f.e4_per_mradps_period_q16 = round_to_i32(e);
  if (!(p.cutoff_hz > 0.0f) || !is_finite(p.cutoff_hz)) {
    f.alpha_q12 = 4096;
  } else {
    const int32_t a = round_to_i32(velocity_filter_alpha(p, period_s) * 4096.0f);
    f.alpha_q12 = static_cast<int16_t>(a < 1 ? 1 : (a > 4096 ? 4096 : a));
  }
  f.valid = 1u;
  return f;
}

/// Restarts at encoder count counts with zero velocity: the whole window reads counts, so the
/// estimate rises from 0 over the first W periods of motion.
inline void fixed_velocity_reset(FixedVelocityEstimator& est, int32_t counts) {
  for (uint8_t i = 0; i < kVelocityWindowMax; ++i) est.counts_hist[i] = counts;
  est.head = 0;
  est.raw_q3 = 0;
  est.filtered_q3 = 0;
}

namespace detail {
inline void fixed_velocity_push(FixedVelocityEstimator& est, int32_t counts) {
  est.head = static_cast<uint8_t>(est.head + 1 == kVelocityWindowMax ? 0 : est.head + 1);
  est.counts_hist[est.head] = counts;
}
}  // namespace detail

/// Feeds the count sampled ticks loop periods after the previous one (1 normally); returns the
/// filtered velocity in 1/8 of 1e-3 rad/s. ticks = 0 holds everything. A late cycle (ticks = 2)
/// fills the period it missed with the midpoint count; a longer gap (a stalled loop, reported as
/// an overrun by the firmware) restarts the window at the new count and holds the filtered
/// estimate, rather than difference across an unknown motion.
inline int32_t fixed_velocity_update(FixedVelocityEstimator& est, const FixedVelocityParams& p,
                                     int32_t counts, uint8_t ticks) {
  if (!p.valid || ticks == 0) return est.filtered_q3;
  if (ticks == 2) {
    const int32_t prev = est.counts_hist[est.head];
    detail::fixed_velocity_push(est, (prev >> 1) + (counts >> 1));  // no overflow
  } else if (ticks > 2) {
    const int32_t held = est.filtered_q3;
    fixed_velocity_reset(est, counts);
    est.filtered_q3 = held;
    return held;
  }
  // The count W periods back (the ring is longer than any window).
  const int16_t back = static_cast<int16_t>(est.head) - static_cast<int16_t>(p.window - 1);
  const uint8_t old = static_cast<uint8_t>(back < 0 ? back + kVelocityWindowMax : back);
  int32_t diff;
  if (__builtin_sub_overflow(counts, est.counts_hist[old], &diff)) {
    diff = counts > 0 ? INT32_MAX : INT32_MIN;  // a corrupt count: saturate, never wrap
  }
  const int32_t raw = (sat_i32(diff, p.diff_limit_counts) * p.v_per_count_q8 + 128) >> 8;
  detail::fixed_velocity_push(est, counts);
  est.raw_q3 = raw;
  if (p.alpha_q12 >= 4096) {
    est.filtered_q3 = raw;
  } else {
    // |raw - filtered| < 2^19 and alpha < 2^12: the product fits int32.
    est.filtered_q3 += ((raw - est.filtered_q3) * p.alpha_q12 + 2048) >> 12;
  }
  return est.filtered_q3;
}

/// Longest extrapolation of a set-point (loop periods): a command older than this holds its last
/// extrapolated angle (the firmware's watchdog stops the motors long after, at 50 ms).
const uint8_t kFixedExtrapolateMaxPeriods = 8;

/// q_des advanced by qd_des over age_periods loop periods (first-order hold between commands
/// that arrive slower than the servo runs), saturated to the angle range. Uses the period scale
/// of the velocity estimator's params (both derive from the same loop period).
inline int16_t fixed_extrapolate_q_des(const FixedServoCommand& cmd, uint8_t age_periods,
                                       const FixedVelocityParams& p) {
  if (age_periods == 0 || cmd.qd_des_mradps == 0) return cmd.q_des_e4;
  const int32_t n =
      age_periods > kFixedExtrapolateMaxPeriods ? kFixedExtrapolateMaxPeriods : age_periods;
  // scale < 2^12 (fixed_velocity_derive refuses periods >= 6.25 ms): |qd| n scale < 2^30.
  const int32_t offset =
      (static_cast<int32_t>(cmd.qd_des_mradps) * n * p.e4_per_mradps_period_q16 + 32768) >> 16;
  return static_cast<int16_t>(sat_i32(static_cast<int32_t>(cmd.q_des_e4) + offset, kFixedMax16));
}

/// The estimate in 1e-3 rad/s (rounded): what the servo uses and telemetry reports.
inline int16_t fixed_velocity_mradps(const FixedVelocityEstimator& est) {
  const int32_t v =
      (est.filtered_q3 + (1 << (kFixedVelocityFracBits - 1))) >> kFixedVelocityFracBits;
  return static_cast<int16_t>(sat_i32(v, kFixedMax16));
}

}  // namespace servo
}  // namespace stride
