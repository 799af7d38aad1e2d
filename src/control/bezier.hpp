// Bezier polynomials on a phase s in [0, 1] and the SSP output targets of paper eqs. (5)-(8):
// COM height, swing-foot x and z (all relative to the stance foot) and constant pelvis pitch.
// Every output comes with its TIME derivative (d/dt = d/ds / t_ssp; upstream returned d/ds).
#pragma once

#include <array>
#include <cstddef>

namespace stride::control {

/// Clamps a phase to [0, 1]; NaN maps to 0 so a bad clock yields a defined target.
constexpr double clamp_phase(double s) {
  if (!(s > 0.0)) return 0.0;  // also catches NaN
  return s < 1.0 ? s : 1.0;
}

namespace detail {

// De Casteljau: numerically stable, O(M^2) on a stack copy, no allocation.
template <std::size_t M>
constexpr double de_casteljau(std::array<double, M> p, double s) {
  for (std::size_t level = M - 1; level > 0; --level) {
    for (std::size_t i = 0; i < level; ++i) p[i] = (1.0 - s) * p[i] + s * p[i + 1];
  }
  return p[0];
}

}  // namespace detail

/// Degree-N Bezier polynomial b(s) = sum_i coeffs[i] C(N,i) s^i (1-s)^(N-i); s is clamped to
/// [0, 1] by both value() and ds() (ds() is the polynomial's slope at the clamped phase).
template <int N>
struct Bezier {
  static_assert(N >= 1, "Bezier degree must be at least 1");
  std::array<double, N + 1> coeffs{};  ///< control points (b(0) = coeffs[0], b(1) = coeffs[N])

  /// b(s), in the units of the control points.
  constexpr double value(double s) const { return detail::de_casteljau(coeffs, clamp_phase(s)); }

  /// db/ds (per unit phase); divide by the phase duration for a time derivative.
  constexpr double ds(double s) const {
    std::array<double, N> diff{};
    for (int i = 0; i < N; ++i) diff[i] = N * (coeffs[i + 1] - coeffs[i]);
    return detail::de_casteljau(diff, clamp_phase(s));
  }
};

/// Horizontal blend b_h (eqs. 5-6): upstream's degree-4 points [0, 0, 1, 1, 1]; 0 -> 1 with zero
/// slope at both ends (and zero curvature at s = 1), front-loaded: b_h(0.5) = 0.6875, so the swing
/// foot is near its target before the (often early) touchdown.
constexpr Bezier<4> horizontal_blend() { return Bezier<4>{{0.0, 0.0, 1.0, 1.0, 1.0}}; }

/// Swing-foot height b_v (eq. 7), degree 5: z_start at s = 0, exactly z_max with zero slope at
/// s = 0.5, z_end at s = 1. The 2nd and 5th points sit a third of the way from each end towards
/// z_max (upstream's lift-off / strike slopes); the middle two are solved for the s = 0.5
/// conditions, which upstream's fixed points [z0, h/3, h, h, h/3, z_end] missed (peak 0.0436 for
/// h = 0.06). For z_start, z_end < z_max the s = 0.5 point is the global maximum.
Bezier<5> swing_z_bezier(double z_start_m, double z_max_m, double z_end_m);

/// Gait-shape parameters of one SSP; defaults are the paper's/upstream's values.
struct GaitParams {
  double t_ssp_s = 0.3;           ///< SSP duration [s], > 0
  double z0_m = 0.34;             ///< H-LIP COM height above the stance foot [m], > 0
  double swing_height_m = 0.06;   ///< swing-foot apex height z_max at mid-step [m], > 0
  double swing_z_end_m = -0.005;  ///< swing target height at s = 1, z_neg [m], <= 0 (strike)
};

/// Throws std::invalid_argument if a GaitParams field is non-finite or out of its range.
void validate_gait_params(const GaitParams& params);

/// Phase s = t / t_ssp clamped to [0, 1]; a non-positive or NaN t_ssp gives s = 1 (step over).
double gait_phase(double t_in_step_s, double t_ssp_s);

/// Desired SSP outputs (relative to the stance foot, SI) and their time derivatives.
struct OutputTargets {
  double phase = 0.0;            ///< s = t / t_ssp in [0, 1]
  double com_z_m = 0.0;          ///< COM height target (eq. 6) [m]
  double com_z_dot_mps = 0.0;    ///< its time derivative [m/s]
  double swing_x_m = 0.0;        ///< swing-foot horizontal target (eq. 5) [m]
  double swing_x_dot_mps = 0.0;  ///< its time derivative [m/s]
  double swing_z_m = 0.0;        ///< swing-foot height target (eq. 7) [m]
  double swing_z_dot_mps = 0.0;  ///< its time derivative [m/s]
  double pitch_rad = 0.0;        ///< pelvis pitch target (constant) [rad]
  double pitch_dot_radps = 0.0;  ///< its time derivative (0) [rad/s]
};

/// Output targets at t_in_step_s into the SSP. x_sw_plus_m / z_sw_plus_m: swing foot x / z rel.
/// the stance foot at the start of the SSP; z_com_plus_m: COM height rel. the stance foot then;
/// u_m: commanded step length. Outside [0, t_ssp] the targets hold their end value with zero
/// derivative. Never throws (validate params once with validate_gait_params).
OutputTargets gait_outputs(const GaitParams& params, double t_in_step_s, double x_sw_plus_m,
                           double z_sw_plus_m, double z_com_plus_m, double u_m,
                           double pitch_des_rad);

}  // namespace stride::control
