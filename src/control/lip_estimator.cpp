#include "control/lip_estimator.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/hlip.hpp"

namespace stride::control {

LipStateEstimator::LipStateEstimator(const LipEstimatorParams& p) {
  if (!(p.lambda_per_s > 0) || !(p.dt_s > 0) || !(p.accel_noise_mps2 > 0) ||
      !(p.position_noise_m > 0) || !(p.velocity_noise_mps > 0)) {
    throw std::invalid_argument("LipStateEstimator: all parameters must be positive");
  }
  if (!(p.foot_roll_ratio >= 0) || !(p.position_rate_noise_mps >= 0) ||
      !std::isfinite(p.foot_roll_ratio) || !std::isfinite(p.position_rate_noise_mps)) {
    throw std::invalid_argument(
        "LipStateEstimator: foot_roll_ratio and position_rate_noise_mps must be finite and >= 0");
  }
  transition_ = ssp_transition(p.lambda_per_s, p.foot_roll_ratio, p.dt_s);
  // Zero-order hold of c over dt, to second order in dt: -[dt, lambda^2 dt^2 / 2] / (1 + rho).
  input_ = -Eigen::Vector2d(p.dt_s, 0.5 * p.lambda_per_s * p.lambda_per_s * p.dt_s * p.dt_s) /
           (1.0 + p.foot_roll_ratio);
  const double dt = p.dt_s, q = p.accel_noise_mps2 * p.accel_noise_mps2;
  const double qp = p.position_rate_noise_mps * p.position_rate_noise_mps;
  Eigen::Matrix2d Q;
  Q << q * dt * dt * dt / 3.0 + qp * dt, q * dt * dt / 2.0, q * dt * dt / 2.0, q * dt;
  const Eigen::Matrix2d R = Eigen::Vector2d(p.position_noise_m * p.position_noise_m,
                                            p.velocity_noise_mps * p.velocity_noise_mps)
                                .asDiagonal();
  // Riccati iteration of the filter to its steady state (converges geometrically). Without the
  // velocity measurement H = [1 0]: the gain's second column is zero.
  Eigen::Matrix2d H = Eigen::Matrix2d::Identity();
  if (!p.fuse_kinematic_velocity) H(1, 1) = 0.0;
  Eigen::Matrix2d P = R;
  Eigen::Matrix2d K = Eigen::Matrix2d::Zero();
  for (int i = 0; i < 100000; ++i) {
    const Eigen::Matrix2d P_pred = transition_ * P * transition_.transpose() + Q;
    Eigen::Matrix2d S = H * P_pred * H.transpose() + R;
    K = P_pred * H.transpose() * S.inverse();
    const Eigen::Matrix2d P_next = (Eigen::Matrix2d::Identity() - K * H) * P_pred;
    const double change = (P_next - P).cwiseAbs().maxCoeff();
    P = P_next;
    if (change <= 1e-15 * std::max(1.0, P.cwiseAbs().maxCoeff())) break;
  }
  if (!K.allFinite()) throw std::invalid_argument("LipStateEstimator: gain did not converge");
  gain_ = K;
  if (!p.estimate_disturbance) return;
  if (!(p.disturbance_noise_mps3 > 0) || !std::isfinite(p.disturbance_noise_mps3)) {
    throw std::invalid_argument("LipStateEstimator: disturbance_noise_mps3 must be finite and > 0");
  }
  // Three states [p, v, d], d' = white noise: the LIP's d column integrated over dt (exact for a
  // d held over the update), cosh/sinh of the rolling-foot LIP (omega^2 (1 + rho) = lambda^2).
  with_disturbance_ = true;
  const double w = p.lambda_per_s / std::sqrt(1.0 + p.foot_roll_ratio);
  disturbance_input_ = {(std::cosh(w * dt) - 1.0) / (p.lambda_per_s * p.lambda_per_s),
                        std::sinh(w * dt) / w};
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F.topLeftCorner<2, 2>() = transition_;
  F.topRightCorner<2, 1>() = disturbance_input_;
  Eigen::Matrix3d Q3 = Eigen::Matrix3d::Zero();
  Q3.topLeftCorner<2, 2>() = Q;
  Q3(2, 2) = p.disturbance_noise_mps3 * p.disturbance_noise_mps3 * dt;
  Eigen::Matrix<double, 2, 3> H3 = Eigen::Matrix<double, 2, 3>::Zero();
  H3.leftCols<2>() = H;
  Eigen::Matrix3d P3 = Eigen::Matrix3d::Zero();
  P3.topLeftCorner<2, 2>() = R;
  P3(2, 2) = 1.0;
  Eigen::Matrix<double, 3, 2> K3 = Eigen::Matrix<double, 3, 2>::Zero();
  for (int i = 0; i < 100000; ++i) {
    const Eigen::Matrix3d P_pred = F * P3 * F.transpose() + Q3;
    const Eigen::Matrix2d S = H3 * P_pred * H3.transpose() + R;
    K3 = P_pred * H3.transpose() * S.inverse();
    const Eigen::Matrix3d P_next = (Eigen::Matrix3d::Identity() - K3 * H3) * P_pred;
    const double change = (P_next - P3).cwiseAbs().maxCoeff();
    P3 = P_next;
    if (change <= 1e-15 * std::max(1.0, P3.cwiseAbs().maxCoeff())) break;
  }
  if (!K3.allFinite()) {
    throw std::invalid_argument("LipStateEstimator: disturbance gain did not converge");
  }
  gain_ = K3.topRows<2>();
  gain_d_ = K3.row(2);
}

const Eigen::Vector2d& LipStateEstimator::update(const Eigen::Vector2d& z, double p_rate_offset_mps,
                                                 bool correct_disturbance) {
  x_ = transition_ * x_;
  if (with_disturbance_) x_ += disturbance_input_ * d_;
  if (std::isfinite(p_rate_offset_mps)) x_ += input_ * p_rate_offset_mps;
  if (z.allFinite()) {
    const Eigen::Vector2d innovation = z - x_;  // unfused v: its gain column is zero
    x_ += gain_ * innovation;
    if (with_disturbance_ && correct_disturbance) d_ += gain_d_ * innovation;
  }
  return x_;
}

}  // namespace stride::control
