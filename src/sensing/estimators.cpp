#include "sensing/estimators.hpp"

#include <cmath>
#include <numbers>

namespace stride::sensing {

double PitchFilter::accel_pitch(const std::array<double, 3>& a) {
  // At rest the accelerometer reads R^T (0, 0, g) = (-g sin(pitch), 0, g cos(pitch)).
  return std::atan2(-a[0], a[2]);
}

void PitchFilter::reset(const std::array<double, 3>& accel_mps2) {
  pitch_ = accel_pitch(accel_mps2);
  bias_ = 0.0;
}

double PitchFilter::update(const std::array<double, 3>& a, double gyro_y, double dt_s) {
  const double norm = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  double correction = 0.0;
  if (std::abs(norm - p_.gravity_mps2) < p_.accel_gate_mps2) {
    // Mahony's error, the cross product of the estimated and the measured gravity direction,
    // over g: |a| sin(angle between them) / g, linear in a. Its time average is the error to the
    // mean specific force, whose direction is gravity's over a periodic gait: unbiased. The angle
    // itself, or a gate on |a| that keeps some phases of the step and drops others, averages to
    // a bias (0.024 and -0.039 rad while walking: docs/simulation.md).
    const double err = (-a[0] * std::cos(pitch_) - a[2] * std::sin(pitch_)) / p_.gravity_mps2;
    correction = p_.kp_per_s * err;
    bias_ -= p_.ki_per_s2 * err * dt_s;
  }
  pitch_ += (gyro_y - bias_ + correction) * dt_s;
  return pitch_;
}

double BoomSpeed::update(double yaw_rate_radps, double dt_s) {
  const double v = sign_ * radius_m_ * yaw_rate_radps;
  if (first_ || lowpass_hz_ <= 0.0) {
    speed_ = v;
    first_ = false;
    return speed_;
  }
  const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * lowpass_hz_ * dt_s);
  speed_ += alpha * (v - speed_);
  return speed_;
}

bool Debouncer::update(bool raw, double t_s) {
  if (!started_) {
    started_ = true;
    state_ = candidate_ = raw;
    since_s_ = t_s;
    return state_;
  }
  if (raw != candidate_) {
    candidate_ = raw;
    since_s_ = t_s;
  }
  // Times are sums of a fixed period: absorb their rounding at the boundary.
  if (candidate_ != state_ && t_s - since_s_ >= debounce_s_ - 1e-9) state_ = candidate_;
  return state_;
}

}  // namespace stride::sensing
