// State estimation of the H-LIP state x = [p, v] (COM position and velocity relative to the
// stance foot) from what the hardware measures.
//
// The kinematic measurement (encoders + pelvis IMU pitch -> COM minus stance foot) gives p to
// about a millimetre but v only as well as the encoder velocity estimate allows (one count of a
// 1993.6 cpr encoder over 10 ms is 0.3 rad/s at a joint, ~0.1 m/s at the COM), and a windowed
// difference lags: during a step the swing joints accelerate at hundreds of rad/s^2, so a 5 ms lag
// is a 1-2 rad/s error, which walked the robot backwards in simulation. A steady-state Kalman
// filter with the LIP as process model (p'' = lambda^2 p + w, w white acceleration noise) and the
// precise kinematic p as measurement estimates v without that lag; the kinematic v can be fused
// too (fuse_kinematic_velocity), for encoders fine enough to make it useful.
#pragma once

#include <Eigen/Core>

namespace stride::control {

struct LipEstimatorParams {
  double lambda_per_s = 5.37;     ///< LIP natural frequency sqrt(g / z0)
  double dt_s = 0.001;            ///< update period
  double foot_roll_ratio = 0.0;   ///< rolling feet: p' = v / (1 + rho) (see hlip.hpp)
  double accel_noise_mps2 = 3.0;  ///< process noise density (m/s^2 per sqrt(Hz)): non-LIP-ness
  /// Process noise density on p' (m/s per sqrt(Hz)): how far p' is from v / (1 + rho). 0 for the
  /// COM velocity (p' = v by definition); with the angular momentum as v, the swing leg's
  /// centroidal momentum makes them differ while v' = lambda^2 p stays exact.
  double position_rate_noise_mps = 0.0;
  double position_noise_m = 0.002;       ///< 1-sigma noise of the kinematic p
  double velocity_noise_mps = 0.15;      ///< 1-sigma noise of the kinematic v (if fused)
  bool fuse_kinematic_velocity = false;  ///< also correct with the kinematic v
  /// Also estimate a constant-ish external acceleration d of v (v' = lambda^2 p + d): an external
  /// force such as a push, seen only as the COM drifting from the LIP's prediction. d is a random
  /// walk of this density (m/s^3 per sqrt(Hz)); it sets how fast d follows a change.
  bool estimate_disturbance = false;
  double disturbance_noise_mps3 = 3.0;
};

class LipStateEstimator {
 public:
  /// Computes the steady-state gain; throws std::invalid_argument on bad parameters.
  explicit LipStateEstimator(const LipEstimatorParams& params);
  /// Restarts at a measured state (and no disturbance).
  void reset(const Eigen::Vector2d& x) {
    x_ = x;
    d_ = 0.0;
  }
  /// One predict + correct step with the kinematic measurement z = [p, v]; returns the estimate.
  /// `p_rate_offset_mps` is a measured input c of the process model p' = (v - c) / (1 + rho):
  /// with v the angular momentum about the contact point over m z0, c is the centroidal angular
  /// momentum over m z0 (the swing leg's share, which v carries and the COM does not). A
  /// non-finite z or c is ignored (prediction only, c = 0).
  /// `correct_disturbance` false: d is held (predicted only) this update, e.g. across an impact,
  /// where the kinematic p and the momentum jump in ways the LIP does not model.
  const Eigen::Vector2d& update(const Eigen::Vector2d& z, double p_rate_offset_mps = 0.0,
                                bool correct_disturbance = true);
  /// Re-expresses the estimate relative to a new stance foot `step_m` ahead of the old one.
  void change_stance(double step_m) { x_[0] -= step_m; }
  const Eigen::Vector2d& state() const { return x_; }
  /// The estimated external acceleration d of v (m/s^2); 0 unless estimate_disturbance.
  double disturbance() const { return d_; }
  /// Gain of the disturbance state on the [p, v] innovation (zero unless estimate_disturbance).
  const Eigen::RowVector2d& disturbance_gain() const { return gain_d_; }
  /// The steady-state Kalman gain on [p, v] measurements (second column 0 unless v is fused).
  const Eigen::Matrix2d& gain() const { return gain_; }

 private:
  Eigen::Matrix2d transition_;
  Eigen::Vector2d input_;  ///< effect of a unit p_rate_offset over one update
  Eigen::Matrix2d gain_;
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  // The disturbance state (estimate_disturbance): effect of d on [p, v] over one update, and its
  // row of the gain. The [p, v] part of the filter is then the 3-state filter's.
  bool with_disturbance_ = false;
  Eigen::Vector2d disturbance_input_ = Eigen::Vector2d::Zero();
  Eigen::RowVector2d gain_d_ = Eigen::RowVector2d::Zero();
  double d_ = 0.0;
};

}  // namespace stride::control
