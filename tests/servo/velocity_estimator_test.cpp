#include "control/servo/velocity_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace stride::servo {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TEST(VelocityEstimator, FirstSampleInitialisesAtZeroVelocity) {
  VelocityEstimator est{};
  EXPECT_EQ(velocity_estimator_update(est, {50.0f, 1}, 0.7f, 0.001f), 0.0f);
  EXPECT_EQ(est.initialized, 1u);
  EXPECT_EQ(est.q_prev_rad, 0.7f);
}

TEST(VelocityEstimator, UnfilteredIsTheFiniteDifference) {
  VelocityEstimator est{};
  velocity_estimator_reset(est, 1.0f);
  // Binary-exact values, so float cancellation does not blur the check.
  EXPECT_EQ(velocity_estimator_update(est, {0.0f, 1}, 1.0f + 0x1p-9f, 0x1p-10f), 2.0f);
  EXPECT_EQ(est.qd_raw_radps, 2.0f);
  EXPECT_EQ(velocity_estimator_update(est, {-5.0f, 1}, 1.0f + 0x1p-10f, 0x1p-11f), -2.0f);
}

TEST(VelocityEstimator, StepResponseIsFirstOrder) {
  // A velocity step (ramp in position) from rest: y_k = v (1 - (1 - a)^k).
  const VelocityEstimatorParams params{20.0f, 1};
  const float dt = 0.001f, v = 1.5f;
  const float w_dt = 2.0f * std::numbers::pi_v<float> * 20.0f * dt;
  const float a = w_dt / (1.0f + w_dt);
  EXPECT_FLOAT_EQ(velocity_filter_alpha(params, dt), a);
  VelocityEstimator est{};
  velocity_estimator_reset(est, 0.0f);
  float y = 0.0f;
  for (int k = 1; k <= 400; ++k) {
    y = velocity_estimator_update(est, params, v * dt * static_cast<float>(k), dt);
    const float expected = v * (1.0f - std::pow(1.0f - a, static_cast<float>(k)));
    ASSERT_NEAR(y, expected, 2e-4f) << k;
  }
  EXPECT_NEAR(y, v, 1e-4f);
  // The time constant is 1 / (2 pi f_c): about 63 % after 8 ms at 20 Hz.
  velocity_estimator_reset(est, 0.0f);
  for (int k = 1; k <= 8; ++k) y = velocity_estimator_update(est, params, v * dt * k, dt);
  EXPECT_NEAR(y / v, 1.0 - std::exp(-1.0), 0.03);
}

TEST(VelocityEstimator, RampInVelocityLagsByTheTimeConstant) {
  // q = c t^2 / 2 -> qd = c t; a first-order filter lags a ramp by tau in steady state.
  const float fc = 10.0f, dt = 0.001f, c = 2.0f;
  const double tau = 1.0 / (2.0 * std::numbers::pi * fc);
  VelocityEstimator est{};
  velocity_estimator_reset(est, 0.0f);
  float y = 0.0f;
  const int n = 1000;
  for (int k = 1; k <= n; ++k) {
    const float t = dt * static_cast<float>(k);
    y = velocity_estimator_update(est, {fc, 1}, 0.5f * c * t * t, dt);
  }
  // Steady state: the backward difference is centred dt/2 back and the filter lags by c tau.
  const double expected = c * (n * dt - 0.5 * dt - tau);
  EXPECT_NEAR(y, expected, 2e-3);
}

TEST(VelocityEstimator, NonPositiveDtHoldsAndKeepsThePreviousPosition) {
  VelocityEstimator est{};
  velocity_estimator_reset(est, 0.0f);
  const VelocityEstimatorParams raw{0.0f, 1};
  EXPECT_FLOAT_EQ(velocity_estimator_update(est, raw, 0.001f, 0.001f), 1.0f);
  // Same millisecond: held, and no division by zero.
  EXPECT_FLOAT_EQ(velocity_estimator_update(est, raw, 0.0015f, 0.0f), 1.0f);
  EXPECT_FLOAT_EQ(velocity_estimator_update(est, raw, 0.0015f, -0.001f), 1.0f);
  EXPECT_FLOAT_EQ(velocity_estimator_update(est, raw, 0.0015f, kNaN), 1.0f);
  EXPECT_EQ(est.q_prev_rad, 0.001f);
  // The next valid dt differences against the last accepted position.
  EXPECT_FLOAT_EQ(velocity_estimator_update(est, raw, 0.004f, 0.001f), 3.0f);
  EXPECT_TRUE(std::isfinite(est.qd_radps));
}

TEST(VelocityEstimator, NonFiniteAndOverflowingInputsHold) {
  VelocityEstimator est{};
  velocity_estimator_reset(est, 0.0f);
  EXPECT_EQ(velocity_estimator_update(est, {50.0f, 1}, kNaN, 0.001f), 0.0f);
  EXPECT_EQ(est.q_prev_rad, 0.0f);
  // A denormal dt overflows the quotient: held rather than returning inf.
  EXPECT_EQ(
      velocity_estimator_update(est, {0.0f, 1}, 1.0f, std::numeric_limits<float>::denorm_min()),
      0.0f);
  // Not initialised by a NaN either.
  VelocityEstimator fresh{};
  velocity_estimator_update(fresh, {50.0f, 1}, kNaN, 0.001f);
  EXPECT_EQ(fresh.initialized, 0u);
}

TEST(VelocityEstimator, AlphaIsInUnitIntervalForAnyPositiveDt) {
  for (float dt : {1e-6f, 1e-3f, 0.1f, 10.0f, 1e6f}) {
    const float a = velocity_filter_alpha({100.0f, 1}, dt);
    EXPECT_GT(a, 0.0f);
    EXPECT_LE(a, 1.0f);
  }
  EXPECT_EQ(velocity_filter_alpha({0.0f, 1}, 0.001f), 1.0f);
  EXPECT_EQ(velocity_filter_alpha({kNaN, 1}, 0.001f), 1.0f);
}

}  // namespace
}  // namespace stride::servo

namespace stride::servo {
namespace {

// A W-sample window differences over W intervals: a constant ramp is exact once the window is
// full, and a one-count step is spread over W samples (its size divided by W).
TEST(VelocityEstimatorWindow, RampExactAndCountStepSpread) {
  const VelocityEstimatorParams params{0.0f, 8};
  VelocityEstimator est{};
  const float dt = 0.0005f;
  float v = 0.0f;
  for (int k = 0; k <= 40; ++k) v = velocity_estimator_update(est, params, 2.0f * dt * k, dt);
  EXPECT_NEAR(v, 2.0f, 1e-3f);

  VelocityEstimator step{};
  const float count = 0.00315f;
  velocity_estimator_update(step, params, 0.0f, dt);
  for (int k = 0; k < 20; ++k) velocity_estimator_update(step, params, 0.0f, dt);
  const float first = velocity_estimator_update(step, params, count, dt);
  EXPECT_NEAR(first, count / (8 * dt), 1e-3f);
  float last = first;
  for (int k = 0; k < 7; ++k) last = velocity_estimator_update(step, params, count, dt);
  EXPECT_NEAR(last, count / (8 * dt), 1e-3f);  // still inside the window
  last = velocity_estimator_update(step, params, count, dt);
  EXPECT_NEAR(last, 0.0f, 1e-6f);  // the step has left the window
}

// The estimator before its memos (window time summed and alpha computed on every call), as the
// reference the memoising version must reproduce bit for bit.
struct ReferenceEstimator {
  VelocityEstimator est{};
  float update(const VelocityEstimatorParams& params, float q, float dt) {
    if (!is_finite(q)) return est.qd_radps;
    if (!est.initialized) {
      velocity_estimator_reset(est, q);
      return est.qd_radps;
    }
    if (!(dt > 0.0f) || !is_finite(dt)) return est.qd_radps;
    uint8_t window = params.window_samples == 0 ? 1 : params.window_samples;
    if (window > kVelocityWindowMax - 1) window = kVelocityWindowMax - 1;
    const uint8_t span = window < est.count ? window : est.count;
    float elapsed = dt;
    uint8_t idx = est.head;
    for (uint8_t i = 1; i < span; ++i) {
      elapsed += est.dt_hist[idx];
      idx = static_cast<uint8_t>(idx == 0 ? kVelocityWindowMax - 1 : idx - 1);
    }
    const float raw = (q - est.q_hist[idx]) / elapsed;
    if (!is_finite(raw)) return est.qd_radps;
    est.head = static_cast<uint8_t>(est.head + 1 == kVelocityWindowMax ? 0 : est.head + 1);
    est.q_hist[est.head] = q;
    est.dt_hist[est.head] = dt;
    if (est.count < kVelocityWindowMax) ++est.count;
    est.qd_raw_radps = raw;
    est.qd_radps += velocity_filter_alpha(params, dt) * (raw - est.qd_radps);
    est.q_prev_rad = q;
    return est.qd_radps;
  }
};

TEST(VelocityEstimator, MemoisedFormIsBitIdenticalToTheReference) {
  std::uint32_t state = 777u;
  auto next = [&]() {
    state = state * 1664525u + 1013904223u;
    return state >> 8;
  };
  VelocityEstimator est{};
  ReferenceEstimator ref;
  VelocityEstimatorParams params = {100.0f, 10};
  float q = 0.0f;
  for (int i = 0; i < 100000; ++i) {
    // Mostly a fixed period (the firmware and the simulation), sometimes jitter, a repeated or a
    // zero interval, and now and then new parameters.
    const std::uint32_t r = next() % 100;
    const float dt =
        r < 85 ? 0.004f
               : (r < 95 ? 0.0005f * static_cast<float>(1 + next() % 8) : (r < 98 ? 0.0f : 0.004f));
    if (next() % 5000 == 0) {
      params.window_samples = static_cast<std::uint8_t>(next() % 35);
      params.cutoff_hz = static_cast<float>(next() % 300);
    }
    q += 3.15e-3f * static_cast<float>(static_cast<int>(next() % 5) - 2);
    const float a = velocity_estimator_update(est, params, q, dt);
    const float b = ref.update(params, q, dt);
    ASSERT_EQ(float_bits_u32(a), float_bits_u32(b)) << i;
    ASSERT_EQ(float_bits_u32(est.qd_raw_radps), float_bits_u32(ref.est.qd_raw_radps)) << i;
  }
}

}  // namespace
}  // namespace stride::servo
