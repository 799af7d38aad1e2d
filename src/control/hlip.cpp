#include "control/hlip.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stride::control {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("make_hlip_model: " + what);
}

}  // namespace

HlipModel make_hlip_model(const HlipParams& params) {
  // Written as !(x > 0) so that NaN fails too.
  require(std::isfinite(params.z0_m) && params.z0_m > 0.0, "z0_m must be finite and > 0");
  require(std::isfinite(params.t_ssp_s) && params.t_ssp_s > 0.0, "t_ssp_s must be finite and > 0");
  require(std::isfinite(params.t_dsp_s) && params.t_dsp_s >= 0.0,
          "t_dsp_s must be finite and >= 0");
  require(std::isfinite(params.gravity_mps2) && params.gravity_mps2 > 0.0,
          "gravity_mps2 must be finite and > 0");
  require(std::isfinite(params.foot_roll_ratio) && params.foot_roll_ratio >= 0.0,
          "foot_roll_ratio must be finite and >= 0");

  HlipModel m;
  m.params = params;
  m.lambda_per_s = std::sqrt(params.gravity_mps2 / params.z0_m);
  const double roll = 1.0 + params.foot_roll_ratio;
  m.omega_per_s = m.lambda_per_s / std::sqrt(roll);
  const Eigen::Matrix2d a_ssp = ssp_transition(m, params.t_ssp_s);
  Eigen::Matrix2d dsp;
  dsp << 1.0, params.t_dsp_s / roll, 0.0, 1.0;
  m.A = a_ssp * dsp;
  m.B = -a_ssp.col(0);
  const double half = 0.5 * m.omega_per_s * params.t_ssp_s;
  m.sigma1_per_s = roll * m.omega_per_s / std::tanh(half);
  m.sigma2_per_s = roll * m.omega_per_s * std::tanh(half);
  m.step_period_s = params.t_ssp_s + params.t_dsp_s;
  return m;
}

Eigen::Matrix2d ssp_transition(double lambda_per_s, double t_s) {
  const double lt = lambda_per_s * t_s;
  const double c = std::cosh(lt);
  const double s = std::sinh(lt);
  // sinh(lt)/lambda -> t as lambda -> 0; avoid 0/0 for a degenerate (infinite-height) pendulum.
  const double s_over_lambda = std::abs(lambda_per_s) > 1e-12 ? s / lambda_per_s : t_s;
  Eigen::Matrix2d m;
  m << c, s_over_lambda, lambda_per_s * s, c;
  return m;
}

Eigen::Matrix2d ssp_transition(double lambda_per_s, double foot_roll_ratio, double t_s) {
  const double roll = 1.0 + foot_roll_ratio;
  const double w = lambda_per_s / std::sqrt(roll);
  const double s = std::sinh(w * t_s), c = std::cosh(w * t_s);
  Eigen::Matrix2d m;
  m << c, s / (w * roll), lambda_per_s * lambda_per_s * s / w, c;
  return m;
}

Eigen::Matrix2d ssp_transition(const HlipModel& model, double t_s) {
  return ssp_transition(model.lambda_per_s, model.params.foot_roll_ratio, t_s);
}

Eigen::Vector2d predict_pre_impact(const HlipModel& model, const Eigen::Vector2d& x_now,
                                   double t_in_ssp_s) {
  double remaining_s = model.params.t_ssp_s - t_in_ssp_s;
  // NaN time maps to "no prediction" rather than poisoning the step law.
  if (!(remaining_s > 0.0)) remaining_s = 0.0;
  remaining_s = std::min(remaining_s, model.params.t_ssp_s);
  return ssp_transition(model, remaining_s) * x_now;
}

P1Orbit p1_orbit(const HlipModel& model, double v_des_mps) {
  P1Orbit orbit;
  orbit.u_star_m = v_des_mps * model.step_period_s / (1.0 + model.params.foot_roll_ratio);
  // I - A is never singular for a valid model: A has real eigenvalues with product 1 and
  // trace > 2, so neither is 1.
  orbit.x_star = (Eigen::Matrix2d::Identity() - model.A).inverse() * (model.B * orbit.u_star_m);
  return orbit;
}

P2Orbit p2_orbit(const HlipModel& model, double v_des_mps, double u_left_stance_m) {
  constexpr int kR = static_cast<int>(Side::kRight);
  constexpr int kL = static_cast<int>(Side::kLeft);
  P2Orbit orbit;
  orbit.u_m[kL] = u_left_stance_m;
  orbit.u_m[kR] = 2.0 * v_des_mps * model.step_period_s / (1.0 + model.params.foot_roll_ratio) -
                  u_left_stance_m;

  // Unknowns [x_R; x_L]:  x_R - A x_L = B u_L,  -A x_R + x_L = B u_R.
  // Invertible iff I - A^2 is, i.e. A has no eigenvalue +-1 (true for a valid model, see p1).
  Eigen::Matrix4d m;
  m.topLeftCorner<2, 2>().setIdentity();
  m.topRightCorner<2, 2>() = -model.A;
  m.bottomLeftCorner<2, 2>() = -model.A;
  m.bottomRightCorner<2, 2>().setIdentity();
  Eigen::Vector4d rhs;
  rhs << model.B * orbit.u_m[kL], model.B * orbit.u_m[kR];
  const Eigen::Vector4d x = m.partialPivLu().solve(rhs);
  orbit.x_star[kR] = x.head<2>();
  orbit.x_star[kL] = x.tail<2>();
  return orbit;
}

std::optional<Eigen::RowVector2d> deadbeat_gain(const Eigen::Matrix2d& A,
                                                const Eigen::Vector2d& B) {
  const Eigen::Vector2d ab = A * B;
  const double det = B(0) * ab(1) - B(1) * ab(0);
  // Relative test (sine of the angle between B and AB) so it does not depend on units/scale.
  // Phrased so NaN/inf fall into the failure branch.
  if (!(std::abs(det) > kControllabilityTol * B.norm() * ab.norm())) return std::nullopt;
  // Ackermann with desired characteristic polynomial z^2: K_ack = [0 1] C^-1 A^2, and our
  // convention u = +K x flips the sign. Row 2 of inv([B AB]) is [-B(1), B(0)] / det.
  const Eigen::RowVector2d last_row_inv(-B(1) / det, B(0) / det);
  const Eigen::RowVector2d k = -last_row_inv * (A * A);
  if (!k.allFinite()) return std::nullopt;
  return k;
}

Eigen::RowVector2d analytic_deadbeat_gain(const HlipModel& model) {
  // k1 = 1 makes det(A + B K) = 0 and k2 its trace 0 (nilpotent: deadbeat in two steps).
  const double w = model.omega_per_s, lam2 = model.lambda_per_s * model.lambda_per_s;
  return {1.0, model.params.t_dsp_s / (1.0 + model.params.foot_roll_ratio) +
                   w / (std::tanh(w * model.params.t_ssp_s) * lam2)};
}

LqrResult lqr_gain(const Eigen::Matrix2d& A, const Eigen::Vector2d& B, const Eigen::Matrix2d& Q,
                   double R, const LqrOptions& options) {
  LqrResult result;
  const double q_scale = std::max(1.0, Q.cwiseAbs().maxCoeff());
  const bool symmetric = std::abs(Q(0, 1) - Q(1, 0)) <= 1e-12 * q_scale;
  const bool psd =
      Q(0, 0) >= 0.0 && Q(1, 1) >= 0.0 && Q.determinant() >= -1e-12 * q_scale * q_scale;
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !std::isfinite(R) || !(R > 0.0) ||
      !symmetric || !psd || options.max_iterations < 1 || !(options.tolerance > 0.0)) {
    result.status = LqrStatus::kInvalidInput;
    return result;
  }

  Eigen::Matrix2d p = Q;
  result.status = LqrStatus::kMaxIterations;
  for (int i = 1; i <= options.max_iterations; ++i) {
    const double s = R + B.dot(p * B);  // >= R > 0 while P stays PSD
    const Eigen::RowVector2d k = -(B.transpose() * p * A) / s;
    // Q + A'PA - A'PB s^-1 B'PA, with the last term written through K.
    Eigen::Matrix2d p_next = Q + A.transpose() * p * A + (A.transpose() * p * B) * k;
    p_next = 0.5 * (p_next + p_next.transpose());  // keep rounding from breaking symmetry
    result.iterations = i;
    if (!p_next.allFinite()) {
      result.status = LqrStatus::kDiverged;
      return result;
    }
    const double change = (p_next - p).cwiseAbs().maxCoeff();
    p = p_next;
    if (change <= options.tolerance * std::max(1.0, p.cwiseAbs().maxCoeff())) {
      result.status = LqrStatus::kConverged;
      break;
    }
  }
  result.P = p;
  result.K = -(B.transpose() * p * A) / (R + B.dot(p * B));
  return result;
}

double spectral_radius(const Eigen::Matrix2d& M) {
  const double half_trace = 0.5 * M.trace();
  const double det = M.determinant();
  const double disc = half_trace * half_trace - det;
  if (disc >= 0.0) {
    const double root = std::sqrt(disc);
    return std::max(std::abs(half_trace + root), std::abs(half_trace - root));
  }
  return std::sqrt(det);  // complex pair: |z|^2 = det (> 0 here)
}

double step_length(const Eigen::RowVector2d& K, const Eigen::Vector2d& x_pre,
                   const Eigen::Vector2d& x_star, double u_star_m) {
  return u_star_m + (K * (x_pre - x_star)).value();
}

}  // namespace stride::control
