// Hybrid linear inverted pendulum (H-LIP) step-to-step (S2S) model of the sagittal COM motion,
// its period-1/period-2 orbits and the step-length feedback gains (paper §IV, Xiong's H-LIP).
//
// State x = [p, v]: horizontal COM position and velocity relative to the stance foot, taken at
// pre-impact (end of SSP). Input u = step length = new stance foot x minus old stance foot x.
// One step: DSP of t_dsp (COM velocity constant), then the stance foot changes (p -= u), then a
// passive LIP SSP of t_ssp. Hence x_{k+1} = A x_k + B u_k with
//   A = A_ssp(t_ssp) [[1, t_dsp / (1 + rho)], [0, 1]],  B = -A_ssp(t_ssp) [1, 0]^T.
//
// Rolling feet (rho = foot_roll_ratio >= 0). On a round foot the contact point advances as the
// stance leg turns, by rho times the COM's advance relative to it, so p' = v / (1 + rho) while
// the world speed v still obeys v' = lambda^2 p (the pendulum's force passes through the contact
// point). The SSP is then exp([[0, 1/(1+rho)], [lambda^2, 0]] t), a LIP of frequency
// omega = lambda / sqrt(1 + rho); a step advances the COM by (1 + rho) u, so walking at v takes
// steps u* = v T / (1 + rho). rho = 0 is the paper's point-foot H-LIP.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "core/types.hpp"

namespace stride::control {

/// H-LIP parameters; defaults are the paper's walking experiment (§V: z0 0.34 m, T 0.3 s, no DSP).
struct HlipParams {
  double z0_m = 0.34;          ///< constant COM height above the stance foot [m], > 0
  double t_ssp_s = 0.3;        ///< single-support duration [s], > 0
  double t_dsp_s = 0.0;        ///< double-support duration [s], >= 0
  double gravity_mps2 = 9.81;  ///< gravitational acceleration magnitude [m/s^2], > 0
  /// Contact-point advance per unit of COM advance relative to it on the round feet [-], >= 0
  /// (see file comment; 0 = point feet).
  double foot_roll_ratio = 0.0;
};

/// The S2S map x_{k+1} = A x_k + B u_k of an H-LIP and its derived constants (see file comment).
struct HlipModel {
  HlipParams params;    ///< the parameters this model was built from
  double lambda_per_s;  ///< LIP natural frequency sqrt(g / z0) [1/s]
  double omega_per_s;   ///< SSP frequency lambda / sqrt(1 + foot_roll_ratio) [1/s]
  Eigen::Matrix2d A;    ///< S2S state matrix (pre-impact to next pre-impact)
  Eigen::Vector2d B;    ///< S2S input matrix (column) for the step length u [m]
  /// P1 orbital slope (1 + rho) omega coth(omega t_ssp / 2): v* = sigma1 p* [1/s]
  double sigma1_per_s;
  /// P2 orbital slope (1 + rho) omega tanh(omega t_ssp / 2): v = sigma2 p + d2 [1/s]
  double sigma2_per_s;
  double step_period_s;  ///< step period T = t_ssp + t_dsp [s]
};

/// Builds the H-LIP S2S model; throws std::invalid_argument for non-finite or out-of-range params.
HlipModel make_hlip_model(const HlipParams& params);

/// Passive LIP transition over t_s seconds: [[cosh, sinh/lambda], [lambda sinh, cosh]](lambda t).
/// Negative t_s propagates backwards; callers predicting a pre-impact state should clamp t_s >= 0.
Eigen::Matrix2d ssp_transition(double lambda_per_s, double t_s);
/// SSP transition on rolling feet, exp([[0, 1/(1+rho)], [lambda^2, 0]] t) (see file comment);
/// rho = 0 is the LIP's. lambda_per_s > 0, foot_roll_ratio >= 0.
Eigen::Matrix2d ssp_transition(double lambda_per_s, double foot_roll_ratio, double t_s);
/// The model's SSP transition over t_s seconds.
Eigen::Matrix2d ssp_transition(const HlipModel& model, double t_s);

/// Predicted pre-impact state A_ssp(t_ssp - t) x from the current stance-relative state x at time
/// t_in_ssp_s into the SSP; remaining time is clamped to [0, t_ssp] (an overrun step predicts x).
Eigen::Vector2d predict_pre_impact(const HlipModel& model, const Eigen::Vector2d& x_now,
                                   double t_in_ssp_s);

/// Period-1 orbit: the same step u* every step and the pre-impact state x* it repeats.
struct P1Orbit {
  double u_star_m;         ///< step length v_des T [m]
  Eigen::Vector2d x_star;  ///< pre-impact [p m, v m/s] rel. stance foot, (I - A) x* = B u*
};

/// P1 orbit walking at mean speed v_des_mps [m/s] (p* = u*/(2 + t_dsp sigma1), v* = sigma1 p*).
P1Orbit p1_orbit(const HlipModel& model, double v_des_mps);

/// Period-2 orbit, indexed by stance side s = static_cast<int>(Side): 0 = right, 1 = left stance.
/// For the step whose stance foot is side s: x_star[s] is its pre-impact state relative to foot s,
/// and u_m[s] is the step taken at the end of it (the other foot lands u_m[s] ahead of foot s).
/// So x_star[L] = A x_star[R] + B u_m[R] and x_star[R] = A x_star[L] + B u_m[L].
struct P2Orbit {
  double u_m[2];              ///< step length taken at the end of stance s [m]
  Eigen::Vector2d x_star[2];  ///< pre-impact [p m, v m/s] of stance s, relative to foot s
};

/// P2 orbit with mean speed v_des_mps: u_m[left] = u_left_stance_m, u_m[right] = 2 v T - u_left.
/// Both states lie on v = sigma2 p + d2, d2 = lambda^2 sech^2(lambda t_ssp/2) T v/(lambda^2 t_dsp
/// + 2 sigma2), and p_s = (u_s - t_dsp d2)/(2 + t_dsp sigma2) (same-stance u, unlike upstream).
P2Orbit p2_orbit(const HlipModel& model, double v_des_mps, double u_left_stance_m);

/// Relative tolerance of the controllability test |det[B AB]| <= tol |B| |AB| in deadbeat_gain.
inline constexpr double kControllabilityTol = 1e-9;

/// Deadbeat step gain K (row, u = u* + K (x - x*)) placing both eigenvalues of A + B K at 0, via
/// Ackermann's formula K = -[0 1] [B AB]^-1 A^2; nullopt if (A, B) is (numerically) uncontrollable
/// per kControllabilityTol or non-finite. Works for any (A, B), e.g. an adaptive estimate.
std::optional<Eigen::RowVector2d> deadbeat_gain(const Eigen::Matrix2d& A, const Eigen::Vector2d& B);

/// Closed-form deadbeat gain of the nominal H-LIP: [1, t_dsp / (1 + rho) + omega coth(omega t_ssp)
/// / lambda^2], which is [1, t_dsp + coth(lambda t_ssp) / lambda] for point feet (rho = 0).
Eigen::RowVector2d analytic_deadbeat_gain(const HlipModel& model);

/// Why lqr_gain stopped.
enum class LqrStatus {
  kConverged,      ///< Riccati iteration met the tolerance
  kMaxIterations,  ///< tolerance not met within max_iterations (K, P are the last iterate)
  kDiverged,       ///< P became non-finite, e.g. (A, B) not stabilizable (K, P are zero)
  kInvalidInput,   ///< non-finite input, R <= 0, or Q not symmetric positive semidefinite
};

/// Stopping rule of the Riccati iteration in lqr_gain.
struct LqrOptions {
  double tolerance = 1e-12;    ///< stop when max|P_{i+1} - P_i| <= tolerance * max(1, max|P|)
  int max_iterations = 10000;  ///< hard cap on Riccati iterations
};

/// Result of lqr_gain.
struct LqrResult {
  Eigen::RowVector2d K = Eigen::RowVector2d::Zero();  ///< step gain, u = u* + K (x - x*)
  Eigen::Matrix2d P = Eigen::Matrix2d::Zero();        ///< cost-to-go matrix (DARE solution)
  int iterations = 0;                                 ///< Riccati iterations performed
  LqrStatus status = LqrStatus::kInvalidInput;        ///< convergence report
};

/// Infinite-horizon discrete LQR for cost sum x'Qx + R u^2: iterates the DARE from P = Q and
/// returns K = -(R + B'PB)^-1 B'PA. Never throws; check status.
LqrResult lqr_gain(const Eigen::Matrix2d& A, const Eigen::Vector2d& B, const Eigen::Matrix2d& Q,
                   double R, const LqrOptions& options = {});

/// Largest eigenvalue magnitude of a 2x2 matrix (closed form; < 1 means a stable S2S loop).
double spectral_radius(const Eigen::Matrix2d& M);

/// H-LIP step law u = u* + K (x_pre - x*) [m]; x_pre is the (predicted) pre-impact state of the
/// step in progress, relative to its stance foot. No clamping: limits are the caller's policy.
double step_length(const Eigen::RowVector2d& K, const Eigen::Vector2d& x_pre,
                   const Eigen::Vector2d& x_star, double u_star_m);

}  // namespace stride::control
