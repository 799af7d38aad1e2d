#include "sim/sensor_models.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace stride::sim {

void GaussianNoise::reseed(std::uint64_t seed) {
  engine_.seed(seed);
  spare_ = 0.0;
  has_spare_ = false;
}

double GaussianNoise::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // 53 random bits per uniform; u1 in (0, 1] keeps log() finite, u2 in [0, 1).
  constexpr double kTwoPowMinus53 = 1.0 / 9007199254740992.0;
  const double u1 = static_cast<double>((engine_() >> 11) + 1) * kTwoPowMinus53;
  const double u2 = static_cast<double>(engine_() >> 11) * kTwoPowMinus53;
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double phi = 2.0 * std::numbers::pi * u2;
  spare_ = r * std::sin(phi);
  has_spare_ = true;
  return r * std::cos(phi);
}

// ---------------------------------------------------------------------------------------------

SensorErrors draw_sensor_errors(const SensorErrorSpread& sigma, std::uint64_t seed) {
  GaussianNoise n(seed);
  SensorErrors e;
  for (double& z : e.encoder_zero_rad) z = n.next(sigma.encoder_zero_rad);
  e.pelvis_gyro_bias_radps = n.next(sigma.pelvis_gyro_bias_radps);
  for (std::size_t k = 0; k < 3; ++k) {
    e.pelvis_accel_bias_mps2[k] = n.next(sigma.pelvis_accel_bias_mps2[k]);
  }
  e.boom_gyro_bias_radps = n.next(sigma.boom_gyro_bias_radps);
  return e;
}

// ---------------------------------------------------------------------------------------------

namespace {
// Physics times are sums of a fixed step; absorb their rounding when comparing against schedules.
constexpr double kTimeTolerance_s = 1e-9;
}  // namespace

EncoderModel::EncoderModel(const EncoderParams& params)
    : params_(params),
      config_{static_cast<float>(params.counts_per_rev)},
      filter_{
          servo::fixed_velocity_derive({static_cast<float>(params.velocity_cutoff_hz),
                                        static_cast<std::uint8_t>(params.velocity_window_samples)},
                                       config_, static_cast<float>(params.sample_period_s))} {
  if (!filter_.valid) {
    throw std::invalid_argument(
        "encoder velocity estimator: the sample period (" + std::to_string(params.sample_period_s) +
        " s), window (" + std::to_string(params.velocity_window_samples) +
        " samples) and counts/rev do not fit the firmware's integer estimator (one count over the "
        "window must be below 32.767 rad/s, the period below 6.25 ms)");
  }
}

std::int32_t EncoderModel::counts(double q_true_rad) const {
  const double c = std::floor((q_true_rad - params_.zero_offset_rad) * params_.counts_per_rev /
                              (2.0 * std::numbers::pi));
  // A real 32-bit counter wraps; the legs never get near that, so saturate instead of UB.
  if (std::isnan(c)) return 0;
  constexpr double kMax = 2147483647.0;
  return static_cast<std::int32_t>(std::clamp(c, -kMax, kMax));
}

double EncoderModel::counts_to_rad(std::int32_t c) const {
  return static_cast<double>(servo::counts_to_rad(c, config_));
}

double EncoderModel::resolution_rad() const {
  return 2.0 * std::numbers::pi / params_.counts_per_rev;
}

void EncoderModel::reset(double time_s, double q_true_rad) {
  last_counts_ = counts(q_true_rad);
  position_rad_ = counts_to_rad(last_counts_);
  servo::fixed_velocity_reset(estimator_, last_counts_);
  last_sample_time_s_ = time_s;
  next_sample_time_s_ = time_s + params_.sample_period_s;
  started_ = true;
}

void EncoderModel::update(double time_s, double q_true_rad) {
  if (!started_) {
    reset(time_s, q_true_rad);
    return;
  }
  if (params_.sample_period_s > 0.0 && time_s + kTimeTolerance_s < next_sample_time_s_) return;
  sample(time_s, q_true_rad);
}

void EncoderModel::sample(double time_s, double q_true_rad) {
  last_counts_ = counts(q_true_rad) + error_counts_;
  position_rad_ = counts_to_rad(last_counts_);
  // One sample per firmware period, as its tick-driven loop takes them.
  servo::fixed_velocity_update(estimator_, filter_, last_counts_, 1);
  last_sample_time_s_ = time_s;
  if (params_.sample_period_s > 0.0) {
    next_sample_time_s_ += params_.sample_period_s;
    // Called less often than the period: resume the schedule from now instead of bursting.
    if (next_sample_time_s_ <= time_s + kTimeTolerance_s) {
      next_sample_time_s_ = time_s + params_.sample_period_s;
    }
  }
}

// ---------------------------------------------------------------------------------------------

PelvisImuModel::PelvisImuModel(const ImuNoiseParams& params, std::uint64_t seed)
    : params_(params), noise_(seed) {}

ImuReading PelvisImuModel::sample(const ImuTruth& truth) {
  ImuReading r;
  r.pitch_rate_radps =
      truth.pitch_rate_radps + params_.gyro_bias_radps + noise_.next(params_.gyro_noise_std_radps);
  for (int i = 0; i < 3; ++i) {
    r.accel_mps2[i] = truth.accel_mps2[i] + params_.accel_bias_mps2[i] +
                      noise_.next(params_.accel_noise_std_mps2);
  }
  return r;
}

// ---------------------------------------------------------------------------------------------

BoomImuModel::BoomImuModel(const BoomImuParams& params, std::uint64_t seed)
    : params_(params), noise_(seed) {
  if (!(params.radius_m > 0.0)) throw std::invalid_argument("boom IMU: radius must be positive");
}

double BoomImuModel::sample(double true_speed_mps) {
  return true_speed_mps / params_.radius_m + params_.gyro_bias_radps +
         noise_.next(params_.gyro_noise_std_radps);
}

// ---------------------------------------------------------------------------------------------

ContactSwitchModel::ContactSwitchModel(const ContactSwitchParams& params, std::uint64_t seed)
    : params_(params), engine_(seed), changed_at_s_(-std::numeric_limits<double>::infinity()) {
  if (!(params.bounce_s >= 0.0)) throw std::invalid_argument("contact switch: bounce_s < 0");
}

double ContactSwitchModel::uniform() {
  return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0);
}

void ContactSwitchModel::update(double time_s, double normal_force_N) {
  const bool closed = normal_force_N > params_.threshold_N;  // NaN force reads as open
  if (closed == closed_) return;
  closed_ = closed;
  changed_at_s_ = time_s;
  num_edges_ = 0;
  if (params_.bounce_s <= 0.0) return;
  // 1..kMaxBounces gaps at the old level, their edges uniform in the window and sorted (the first
  // edge is after the change: the contacts touch, or part, before they bounce).
  num_edges_ = 2 * (1 + static_cast<int>(uniform() * kMaxBounces));
  for (int i = 0; i < num_edges_; ++i) {
    const double t = params_.bounce_s * (1.0 - uniform());  // (0, bounce_s]
    int k = i;
    for (; k > 0 && edges_[k - 1] > t; --k) edges_[k] = edges_[k - 1];
    edges_[k] = t;
  }
}

bool ContactSwitchModel::read(double time_s) const {
  const double since = time_s - changed_at_s_;
  if (!(since < params_.bounce_s)) return closed_;
  int passed = 0;
  while (passed < num_edges_ && edges_[passed] <= since) ++passed;
  return (passed % 2 == 1) ? !closed_ : closed_;
}

}  // namespace stride::sim
