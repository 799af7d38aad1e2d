// Joint velocity from encoder positions, in float: the reference model of the estimator the motor
// controller runs. The firmware and the simulation share its integer form (fixed_servo.h), so the
// simulated Observation::joint_velocity_radps has the robot's quantization noise, lag and filter.
//
// Discretisation: raw velocity v_k = (q_k - q_{k-W}) / (t_k - t_{k-W}), a backward difference
// over the last W accepted samples and their *measured* intervals (W = window_samples; W = 1 is
// the plain one-sample difference). A window is what makes a coarse encoder usable: one count of
// 1993.6 cpr over one 0.5 ms sample is a 6.3 rad/s step, over a 10 ms window 0.3 rad/s. Then the
// first-order low-pass tau dy/dt = v - y with tau = 1 / (2 pi f_c), discretised by backward
// (implicit) Euler:
//   y_k = y_{k-1} + a (v_k - y_{k-1}),   a = dt / (tau + dt) = w dt / (1 + w dt),  w = 2 pi f_c.
// Backward Euler needs no exp(), is stable for every dt > 0 (0 < a < 1) and tracks a varying loop
// period; for w dt << 1 it matches the exact zero-order-hold pole 1 - exp(-w dt) to O((w dt)^2).
// f_c <= 0 (or non-finite) disables the filter: y_k = v_k.
//
// dt <= 0 (two loop iterations inside one timer tick; upstream divided by such a zero millis()
// delta) or a non-finite dt/q: the previous estimate is held and q_prev is kept, so the motion of
// the skipped interval is differenced over the next valid, correctly measured dt.
//
// Freestanding (see motor_model.h): C++11 subset, no std::, no heap, float only.
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

#include "control/servo/motor_model.h"

namespace stride {
namespace servo {

/// Longest difference window, in samples (the ring buffer is this long: 4 joints x 32 x 8 bytes
/// fit the Mega's RAM easily).
static const uint8_t kVelocityWindowMax = 32;

/// Parameters of the velocity estimator.
struct VelocityEstimatorParams {
  float cutoff_hz;         ///< low-pass cutoff f_c (Hz); <= 0 passes the raw difference through
  uint8_t window_samples;  ///< difference window W in samples, 1..kVelocityWindowMax (0 means 1)
};

/// State of one joint's velocity estimator; zero-initialise ({}) or velocity_estimator_reset().
struct VelocityEstimator {
  float q_prev_rad;                   ///< last accepted position (rad)
  float qd_raw_radps;                 ///< last raw windowed difference (rad/s), for diagnostics
  float qd_radps;                     ///< filtered velocity estimate (rad/s)
  uint8_t initialized;                ///< 0 until the first valid position has been seen
  float q_hist[kVelocityWindowMax];   ///< ring buffer of accepted positions (rad)
  float dt_hist[kVelocityWindowMax];  ///< interval that preceded each of them (s)
  uint8_t head;                       ///< index of the newest entry
  uint8_t count;                      ///< valid entries (<= kVelocityWindowMax)
  // Memos of values that only change with dt or the parameters (a loop at a fixed rate computes
  // them once): the same float operations on the same inputs, so the results are bit-identical
  // to computing them every call. Keyed on IEEE bits; key 0 (dt = +0, never accepted) = empty.
  uint8_t uniform_dt;      ///< newest consecutive dt_hist entries with the bits of dt_hist[head]
  uint32_t alpha_dt_bits;  ///< dt of the memoised alpha
  uint32_t alpha_fc_bits;  ///< cutoff of the memoised alpha
  float alpha;
  uint32_t elapsed_dt_bits;  ///< dt of the memoised window time (every interval in it = dt)
  uint8_t elapsed_span;      ///< span of the memoised window time
  float elapsed_s;
};

/// Starts the estimator at position q_rad (rad) with zero velocity.
inline void velocity_estimator_reset(VelocityEstimator& est, float q_rad) {
  est.q_prev_rad = q_rad;
  est.qd_raw_radps = 0.0f;
  est.qd_radps = 0.0f;
  est.initialized = is_finite(q_rad) ? 1u : 0u;
  est.head = 0;
  est.count = 1;
  est.q_hist[0] = q_rad;
  est.dt_hist[0] = 0.0f;
  est.uniform_dt = 1;
  est.alpha_dt_bits = 0;
  est.alpha_fc_bits = 0;
  est.alpha = 0.0f;
  est.elapsed_dt_bits = 0;
  est.elapsed_span = 0;
  est.elapsed_s = 0.0f;
}

/// Low-pass coefficient a in (0, 1] for a sample interval dt_s > 0 (s) and cutoff_hz (Hz).
inline float velocity_filter_alpha(const VelocityEstimatorParams& params, float dt_s) {
  if (!(params.cutoff_hz > 0.0f) || !is_finite(params.cutoff_hz)) return 1.0f;
  const float w_dt = 2.0f * kPi * params.cutoff_hz * dt_s;
  return w_dt / (1.0f + w_dt);
}

/// Feeds position q_rad (rad) measured dt_s (s) after the previous call; returns the velocity
/// estimate (rad/s). The first valid sample initialises the state and returns 0.
inline float velocity_estimator_update(VelocityEstimator& est,
                                       const VelocityEstimatorParams& params, float q_rad,
                                       float dt_s) {
  if (!is_finite(q_rad)) return est.qd_radps;
  if (!est.initialized) {
    velocity_estimator_reset(est, q_rad);
    return est.qd_radps;
  }
  if (!(dt_s > 0.0f) || !is_finite(dt_s)) return est.qd_radps;
  uint8_t window = params.window_samples == 0 ? 1 : params.window_samples;
  if (window > kVelocityWindowMax - 1) window = kVelocityWindowMax - 1;
  // The sample W back and the time since it: sum of the W newest intervals (this one included).
  const uint8_t span = window < est.count ? window : est.count;
  const uint32_t dt_bits = float_bits_u32(dt_s);
  // The span - 1 newest intervals all equal dt: the window time is dt summed span times.
  const bool uniform =
      span <= 1 || (est.uniform_dt >= span - 1 && float_bits_u32(est.dt_hist[est.head]) == dt_bits);
  float elapsed_s;
  uint8_t idx;
  if (uniform && est.elapsed_span == span && est.elapsed_dt_bits == dt_bits) {
    elapsed_s = est.elapsed_s;
    const int16_t back = static_cast<int16_t>(est.head - (span - 1));
    idx = static_cast<uint8_t>(back < 0 ? back + kVelocityWindowMax : back);
  } else {
    elapsed_s = dt_s;
    idx = est.head;
    for (uint8_t i = 1; i < span; ++i) {
      elapsed_s += est.dt_hist[idx];
      idx = static_cast<uint8_t>(idx == 0 ? kVelocityWindowMax - 1 : idx - 1);
    }
    if (uniform) {
      est.elapsed_span = span;
      est.elapsed_dt_bits = dt_bits;
      est.elapsed_s = elapsed_s;
    }
  }
  const float q_old = est.q_hist[idx];
  const float qd_raw = (q_rad - q_old) / elapsed_s;
  if (!is_finite(qd_raw)) return est.qd_radps;  // dt so tiny the quotient overflowed
  const bool same_dt = float_bits_u32(est.dt_hist[est.head]) == dt_bits;
  est.uniform_dt =
      same_dt ? static_cast<uint8_t>(est.uniform_dt < kVelocityWindowMax ? est.uniform_dt + 1
                                                                         : kVelocityWindowMax)
              : 1u;
  est.head = static_cast<uint8_t>(est.head + 1 == kVelocityWindowMax ? 0 : est.head + 1);
  est.q_hist[est.head] = q_rad;
  est.dt_hist[est.head] = dt_s;
  if (est.count < kVelocityWindowMax) ++est.count;
  est.qd_raw_radps = qd_raw;
  const uint32_t fc_bits = float_bits_u32(params.cutoff_hz);
  if (dt_bits != est.alpha_dt_bits || fc_bits != est.alpha_fc_bits) {
    est.alpha = velocity_filter_alpha(params, dt_s);
    est.alpha_dt_bits = dt_bits;
    est.alpha_fc_bits = fc_bits;
  }
  est.qd_radps += est.alpha * (qd_raw - est.qd_radps);
  est.q_prev_rad = q_rad;
  return est.qd_radps;
}

}  // namespace servo
}  // namespace stride
