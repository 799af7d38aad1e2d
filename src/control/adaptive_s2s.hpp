// Adaptive step-to-step (S2S) model of paper eqs. (2)-(3): the robot's S2S map is fitted online
// as x_k = Theta^T phi_k with phi_k = [x_{k-1}; u_{k-1}; 1] and Theta^T = [A | B | C], where C is
// the constant offset the nonlinear robot adds to the H-LIP (the source of the speed error).
//
// DATA PAIRING (upstream bug fixed here). One regression sample is three quantities of the SAME
// two consecutive steps, each taken at the same Poincare section (pre-impact, end of SSP):
//   x_prev  pre-impact state [p, v] of step k-1, relative to ITS stance foot,
//   u_prev  the step length taken at that impact (new stance foot x minus old stance foot x),
//   x_now   pre-impact state of step k, relative to the NEW stance foot (the one placed by u_prev).
// Upstream instead paired the state one tick before the switch (old stance frame) with the state
// at the switch tick (new stance frame), which identifies the impact/relabel map, not the S2S map.
//
// Expect C (and the combination of A, B, C seen along the walking orbit) to adapt within ~10
// steps, but the individual A, B entries only over 1e4+ excited steps: the constant regressor
// dominates phi'phi, and walking states hug the unstable eigenvector of A. The step law still
// converges to u*, because x* is the fixed point of the estimate (see adaptive_step_plan).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>

#include "control/hlip.hpp"

namespace stride::control {

/// Parameter matrix Theta (4x2): rows 0-1 = A^T, row 2 = B^T, row 3 = C^T.
using ThetaMatrix = Eigen::Matrix<double, 4, 2>;

/// Tuning of AdaptiveS2S.
struct AdaptiveS2SParams {
  /// Adaptation gain Gamma (paper: 0.4 I). With Gamma = g I, 0 < g < 2 the parameter error
  /// never grows for noise-free data; g = 1 fits each sample exactly (projection).
  Eigen::Matrix4d gamma = 0.4 * Eigen::Matrix4d::Identity();
  /// Box bound on every entry of Theta (same units as the entries); updates are clipped to it.
  double max_abs_param = std::numeric_limits<double>::infinity();
};

/// Online estimator of the robot's S2S map x_k = A x_{k-1} + B u_{k-1} + C (paper eq. 3).
class AdaptiveS2S {
 public:
  /// Starts from (A0, B0, C0); throws std::invalid_argument for non-finite values, a non-finite
  /// gamma, a non-positive/NaN max_abs_param, or an initial Theta outside the bound.
  AdaptiveS2S(const Eigen::Matrix2d& A0, const Eigen::Vector2d& B0, const Eigen::Vector2d& C0,
              const AdaptiveS2SParams& params);
  /// Starts from the nominal H-LIP (A, B) with C = 0, as the paper does.
  explicit AdaptiveS2S(const HlipModel& nominal, const AdaptiveS2SParams& params = {});

  /// One normalized-gradient step with a sample paired as in the file comment. Returns false and
  /// counts a rejection (Theta untouched) if any input, phi'phi, the prediction error or the
  /// result is non-finite. Never throws.
  bool update(const Eigen::Vector2d& x_prev, double u_prev_m, const Eigen::Vector2d& x_now);

  /// Model prediction A x_prev + B u_prev + C of the next pre-impact state.
  Eigen::Vector2d predict(const Eigen::Vector2d& x_prev, double u_prev_m) const;

  /// Current estimate of the S2S state matrix.
  Eigen::Matrix2d A() const { return theta_.topRows<2>().transpose(); }
  /// Current estimate of the S2S input matrix (column, per metre of step).
  Eigen::Vector2d B() const { return theta_.row(2).transpose(); }
  /// Current estimate of the constant offset [m, m/s].
  Eigen::Vector2d C() const { return theta_.row(3).transpose(); }
  /// Current parameter matrix (rows: A^T, B^T, C^T).
  const ThetaMatrix& Theta() const { return theta_; }

  /// Back to the initial Theta; clears the counters.
  void reset();

  /// Number of samples applied since construction / reset().
  int accepted_updates() const { return accepted_; }
  /// Number of samples rejected as non-finite since construction / reset().
  int rejected_updates() const { return rejected_; }
  /// Number of applied updates in which at least one entry hit max_abs_param.
  int clipped_updates() const { return clipped_; }

 private:
  ThetaMatrix theta0_;
  ThetaMatrix theta_;
  AdaptiveS2SParams params_;
  int accepted_ = 0;
  int rejected_ = 0;
  int clipped_ = 0;
};

/// Relative tolerance of the singularity test |det(I - A)| <= tol |I - A|_F^2 in fixed_point.
inline constexpr double kFixedPointTol = 1e-9;

/// Pre-impact state x with (I - A) x = B u* + C: where stepping u* every step is periodic under
/// the (estimated) model. nullopt if I - A is singular per kFixedPointTol or inputs non-finite.
std::optional<Eigen::Vector2d> fixed_point(const Eigen::Matrix2d& A, const Eigen::Vector2d& B,
                                           const Eigen::Vector2d& C, double u_star_m);

/// Step-law ingredients re-derived from the current estimate (target state and gain).
struct AdaptiveStepPlan {
  Eigen::Vector2d x_star;  ///< target pre-impact state [m, m/s] rel. stance foot
  Eigen::RowVector2d K;    ///< step gain for u = u* + K (x - x_star)
  bool x_star_updated;     ///< false: estimate had singular I - A, previous x_star kept
  bool gain_updated;       ///< false: estimate uncontrollable, previous K kept
};

/// x_star = fixed_point(A^, B^, C^, u*) and K = deadbeat_gain(A^, B^), falling back to the
/// previous values when the estimate is degenerate. Call once per step after update().
AdaptiveStepPlan adaptive_step_plan(const AdaptiveS2S& estimator, double u_star_m,
                                    const Eigen::Vector2d& x_star_prev,
                                    const Eigen::RowVector2d& K_prev);

}  // namespace stride::control
