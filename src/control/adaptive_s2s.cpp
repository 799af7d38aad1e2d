#include "control/adaptive_s2s.hpp"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace stride::control {
namespace {

ThetaMatrix pack(const Eigen::Matrix2d& A, const Eigen::Vector2d& B, const Eigen::Vector2d& C) {
  ThetaMatrix theta;
  theta.topRows<2>() = A.transpose();
  theta.row(2) = B.transpose();
  theta.row(3) = C.transpose();
  return theta;
}

}  // namespace

AdaptiveS2S::AdaptiveS2S(const Eigen::Matrix2d& A0, const Eigen::Vector2d& B0,
                         const Eigen::Vector2d& C0, const AdaptiveS2SParams& params)
    : theta0_(pack(A0, B0, C0)), theta_(theta0_), params_(params) {
  if (!theta0_.allFinite()) {
    throw std::invalid_argument("AdaptiveS2S: initial A, B, C must be finite");
  }
  if (!params.gamma.allFinite()) {
    throw std::invalid_argument("AdaptiveS2S: gamma must be finite");
  }
  if (!(params.max_abs_param > 0.0)) {
    throw std::invalid_argument("AdaptiveS2S: max_abs_param must be > 0 (may be +inf)");
  }
  if (theta0_.cwiseAbs().maxCoeff() > params.max_abs_param) {
    throw std::invalid_argument("AdaptiveS2S: initial Theta exceeds max_abs_param");
  }
}

AdaptiveS2S::AdaptiveS2S(const HlipModel& nominal, const AdaptiveS2SParams& params)
    : AdaptiveS2S(nominal.A, nominal.B, Eigen::Vector2d::Zero(), params) {}

bool AdaptiveS2S::update(const Eigen::Vector2d& x_prev, double u_prev_m,
                         const Eigen::Vector2d& x_now) {
  if (!x_prev.allFinite() || !std::isfinite(u_prev_m) || !x_now.allFinite()) {
    ++rejected_;
    return false;
  }
  Eigen::Vector4d phi;
  phi << x_prev, u_prev_m, 1.0;
  // phi'phi >= 1 thanks to the constant regressor, so the normalization never divides by zero.
  const double phi_sq = phi.squaredNorm();
  const Eigen::RowVector2d error = (x_now - theta_.transpose() * phi).transpose();
  ThetaMatrix next = theta_ + (params_.gamma * phi) * (error / phi_sq);
  // Finite but huge data can still overflow (an infinite phi'phi would silently zero the step).
  if (!std::isfinite(phi_sq) || !error.allFinite() || !next.allFinite()) {
    ++rejected_;
    return false;
  }
  const double bound = params_.max_abs_param;
  if (next.cwiseAbs().maxCoeff() > bound) {
    // Projection onto the box: keeps the estimate in a sane set without discarding the sample.
    next = next.cwiseMax(-bound).cwiseMin(bound);
    ++clipped_;
  }
  theta_ = next;
  ++accepted_;
  return true;
}

Eigen::Vector2d AdaptiveS2S::predict(const Eigen::Vector2d& x_prev, double u_prev_m) const {
  Eigen::Vector4d phi;
  phi << x_prev, u_prev_m, 1.0;
  return theta_.transpose() * phi;
}

void AdaptiveS2S::reset() {
  theta_ = theta0_;
  accepted_ = 0;
  rejected_ = 0;
  clipped_ = 0;
}

std::optional<Eigen::Vector2d> fixed_point(const Eigen::Matrix2d& A, const Eigen::Vector2d& B,
                                           const Eigen::Vector2d& C, double u_star_m) {
  const Eigen::Matrix2d m = Eigen::Matrix2d::Identity() - A;
  const double det = m.determinant();
  // Phrased so NaN falls into the failure branch.
  if (!(std::abs(det) > kFixedPointTol * m.squaredNorm())) return std::nullopt;
  Eigen::Matrix2d inv;
  inv << m(1, 1), -m(0, 1), -m(1, 0), m(0, 0);
  const Eigen::Vector2d x = inv * (B * u_star_m + C) / det;
  if (!x.allFinite()) return std::nullopt;
  return x;
}

AdaptiveStepPlan adaptive_step_plan(const AdaptiveS2S& estimator, double u_star_m,
                                    const Eigen::Vector2d& x_star_prev,
                                    const Eigen::RowVector2d& K_prev) {
  const Eigen::Matrix2d a = estimator.A();
  const Eigen::Vector2d b = estimator.B();
  AdaptiveStepPlan plan{x_star_prev, K_prev, false, false};
  if (const auto x = fixed_point(a, b, estimator.C(), u_star_m)) {
    plan.x_star = *x;
    plan.x_star_updated = true;
  }
  if (const auto k = deadbeat_gain(a, b)) {
    plan.K = *k;
    plan.gain_updated = true;
  }
  return plan;
}

}  // namespace stride::control
