// The LIP Kalman filter that estimates the H-LIP state [p, v] from the precise kinematic COM
// position: on an exact LIP trajectory with noisy p its velocity converges to the truth.
#include "control/lip_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "config/config.hpp"
#include "control/hlip.hpp"
#include "control/walking_controller.hpp"

namespace stride::control {
namespace {

// The shipped tuning: config/controller/hlip_walk.yaml as the controller fills it in (lambda from
// z0, dt from the control rate).
LipEstimatorParams WalkParams() {
  const config::Config cfg =
      config::Config::load_file(STRIDE_CONFIG_DIR "/controller/hlip_walk.yaml");
  const WalkingParams w = parse_walking_params(cfg.section(""));
  LipEstimatorParams p = w.estimator;
  p.lambda_per_s = std::sqrt(w.hlip.gravity_mps2 / w.hlip.z0_m);
  p.dt_s = 1.0 / w.rate_hz;
  return p;
}

struct TrackingError {
  double v_rms_mps = 0.0;  ///< over the last `window` samples
  double v_max_abs_mps = 0.0;
  double p_rms_m = 0.0;
};

// Runs the filter over `n` samples of an exact LIP trajectory from x0 with N(0, sigma) noise on p
// (no velocity measurement: it is NaN, as an unfused kinematic v would be useless anyway), starting
// the filter `v_offset` off in velocity. Reports the error over the last `window` samples.
TrackingError Track(const LipEstimatorParams& params, const Eigen::Vector2d& x0, double v_offset,
                    double sigma_m, unsigned seed, int n, int window) {
  LipStateEstimator est(params);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_m);
  const Eigen::Matrix2d step = ssp_transition(params.lambda_per_s, params.dt_s);
  Eigen::Vector2d truth = x0;
  est.reset(x0 + Eigen::Vector2d(0.0, v_offset));
  TrackingError e;
  double v_sq = 0.0, p_sq = 0.0;
  for (int k = 1; k <= n; ++k) {
    truth = step * truth;
    const Eigen::Vector2d z(truth[0] + noise(rng), truth[1] + noise(rng) * 50.0);
    const Eigen::Vector2d& x = est.update(z);
    if (k > n - window) {
      const double ev = x[1] - truth[1];
      v_sq += ev * ev;
      p_sq += (x[0] - truth[0]) * (x[0] - truth[0]);
      e.v_max_abs_mps = std::max(e.v_max_abs_mps, std::abs(ev));
    }
  }
  e.v_rms_mps = std::sqrt(v_sq / window);
  e.p_rms_m = std::sqrt(p_sq / window);
  return e;
}

// One H-LIP step (0.3 s) from a typical post-impact state, the filter started 0.3 m/s off, with
// the shipped tuning and white noise on p of encoder-quantization size (one count, 3.2 mrad, at a
// 0.3 m lever is 0.95 mm; uniform quantization error has sigma = count / sqrt(12) ~ 0.3 mm).
TEST(LipEstimatorTest, VelocityConvergesOnNoisyLipTrajectory) {
  const LipEstimatorParams params = WalkParams();
  for (unsigned seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    const double sigma_m = 0.0003;
    const TrackingError e =
        Track(params, Eigen::Vector2d(-0.03, 0.2), 0.3, sigma_m, seed, 300, 100);
    EXPECT_LT(e.v_rms_mps, 0.05);
    EXPECT_LT(e.v_max_abs_mps, 0.12);
    EXPECT_LT(e.p_rms_m, sigma_m);  // filtering beats the raw measurement
  }
}

// With the process noise matched to an exact LIP (small) the filter handles the full 2 mm of
// position noise the config quotes: the velocity error is then a few cm/s.
TEST(LipEstimatorTest, VelocityConvergesWithLargeNoiseWhenTunedForIt) {
  LipEstimatorParams params = WalkParams();
  params.accel_noise_mps2 = 0.3;
  params.position_noise_m = 0.002;
  for (unsigned seed : {4u, 5u}) {
    SCOPED_TRACE(seed);
    const TrackingError e = Track(params, Eigen::Vector2d(-0.03, 0.2), 0.3, 0.002, seed, 300, 100);
    EXPECT_LT(e.v_rms_mps, 0.05);
  }
}

// Without noise the filter's process model is the truth, so the error decays to ~0.
TEST(LipEstimatorTest, NoiselessMeasurementConvergesToTruth) {
  const LipEstimatorParams params = WalkParams();
  const TrackingError e = Track(params, Eigen::Vector2d(-0.03, 0.2), 0.3, 0.0, 1, 300, 10);
  EXPECT_LT(e.v_max_abs_mps, 1e-4);
  EXPECT_LT(e.p_rms_m, 1e-6);
}

// The estimate does not lag: on a trajectory whose velocity changes by ~0.4 m/s in 0.3 s the
// error does not grow with the acceleration (a finite-difference window would).
TEST(LipEstimatorTest, NoLagOnAcceleratingTrajectory) {
  const LipEstimatorParams params = WalkParams();
  const TrackingError slow = Track(params, Eigen::Vector2d(0.0, 0.1), 0.0, 0.0, 1, 300, 300);
  const TrackingError fast = Track(params, Eigen::Vector2d(0.08, 0.4), 0.0, 0.0, 1, 300, 300);
  EXPECT_LT(slow.v_max_abs_mps, 1e-9);
  EXPECT_LT(fast.v_max_abs_mps, 1e-9);
}

// The gain has no velocity column unless the kinematic velocity is fused.
TEST(LipEstimatorTest, VelocityMeasurementIgnoredUnlessFused) {
  LipEstimatorParams params = WalkParams();
  LipStateEstimator unfused(params);
  EXPECT_DOUBLE_EQ(unfused.gain()(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(unfused.gain()(1, 1), 0.0);
  EXPECT_GT(unfused.gain()(0, 0), 0.0);
  EXPECT_GT(unfused.gain()(1, 0), 0.0);
  params.fuse_kinematic_velocity = true;
  LipStateEstimator fused(params);
  EXPECT_GT(fused.gain()(1, 1), 0.0);
}

// change_stance re-expresses p relative to the new stance foot `step` ahead; v is unchanged.
TEST(LipEstimatorTest, ChangeStanceShiftsPositionByStep) {
  LipStateEstimator est(WalkParams());
  est.reset(Eigen::Vector2d(0.04, 0.25));
  est.change_stance(0.07);
  EXPECT_DOUBLE_EQ(est.state()[0], 0.04 - 0.07);
  EXPECT_DOUBLE_EQ(est.state()[1], 0.25);
  est.change_stance(-0.02);  // a backward step
  EXPECT_DOUBLE_EQ(est.state()[0], 0.04 - 0.07 + 0.02);
}

// A non-finite measurement is ignored: the update is a pure LIP prediction.
TEST(LipEstimatorTest, NanMeasurementIsIgnored) {
  const LipEstimatorParams params = WalkParams();
  LipStateEstimator est(params);
  const Eigen::Vector2d x0(-0.02, 0.3);
  est.reset(x0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Eigen::Vector2d& z : {Eigen::Vector2d(nan, 0.0), Eigen::Vector2d(0.0, nan),
                                   Eigen::Vector2d(std::numeric_limits<double>::infinity(), 0.0)}) {
    est.reset(x0);
    const Eigen::Vector2d predicted = ssp_transition(params.lambda_per_s, params.dt_s) * x0;
    const Eigen::Vector2d x = est.update(z);
    ASSERT_TRUE(x.allFinite());
    EXPECT_NEAR(x[0], predicted[0], 1e-15);
    EXPECT_NEAR(x[1], predicted[1], 1e-15);
  }
  // And it keeps working afterwards.
  const Eigen::Vector2d x = est.update(Eigen::Vector2d(0.0, 0.0));
  EXPECT_TRUE(x.allFinite());
}

// The push observer (estimate_disturbance): on an exact LIP pushed by a constant acceleration d
// of v, the estimate of d converges to it and the state's error vanishes; with the correction
// held (an impact) d does not move; without the option d stays 0.
TEST(LipEstimatorTest, DisturbanceObserverFindsAConstantPush) {
  LipEstimatorParams params = WalkParams();
  params.estimate_disturbance = true;
  params.disturbance_noise_mps3 = 3.0;
  LipStateEstimator est(params);
  const double d = 2.5, lam = params.lambda_per_s, dt = params.dt_s;
  const Eigen::Matrix2d phi = ssp_transition(lam, dt);
  const Eigen::Vector2d gamma((std::cosh(lam * dt) - 1.0) / (lam * lam), std::sinh(lam * dt) / lam);
  // At its equilibrium -d / lambda^2 (the LIP stays there); the filter starts there with d = 0.
  Eigen::Vector2d x(-d / (lam * lam), 0.0);
  est.reset(x);
  for (int k = 0; k < 1500; ++k) {
    x = phi * x + gamma * d;
    est.update(Eigen::Vector2d(x[0], 0.0));  // v unfused: its gain column is zero
  }
  EXPECT_NEAR(est.disturbance(), d, 0.01 * d);
  EXPECT_NEAR(est.state()[1], x[1], 1e-3);
  const double held = est.disturbance();
  x = phi * x + gamma * (d + 5.0);  // a jump the LIP does not explain
  est.update(Eigen::Vector2d(x[0], 0.0), 0.0, /*correct_disturbance=*/false);
  EXPECT_DOUBLE_EQ(est.disturbance(), held);

  LipStateEstimator plain(WalkParams());
  plain.update(Eigen::Vector2d(0.01, 0.0));
  EXPECT_DOUBLE_EQ(plain.disturbance(), 0.0);
  EXPECT_DOUBLE_EQ(plain.disturbance_gain().norm(), 0.0);
  params.disturbance_noise_mps3 = 0.0;
  EXPECT_THROW(LipStateEstimator{params}, std::invalid_argument);
}

TEST(LipEstimatorTest, RejectsNonPositiveParameters) {
  LipEstimatorParams p = WalkParams();
  p.dt_s = 0.0;
  EXPECT_THROW(LipStateEstimator{p}, std::invalid_argument);
  p = WalkParams();
  p.position_noise_m = -1.0;
  EXPECT_THROW(LipStateEstimator{p}, std::invalid_argument);
  p = WalkParams();
  p.lambda_per_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(LipStateEstimator{p}, std::invalid_argument);
}

}  // namespace
}  // namespace stride::control
