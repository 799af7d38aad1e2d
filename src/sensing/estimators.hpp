// What the host computes from its raw sensors, shared by both back-ends: the pelvis pitch from
// the pelvis IMU's gyro and accelerometer, the forward speed from the boom IMU's yaw rate, and the
// foot switches' debouncer. HardwareRobot feeds them the real IMUs and GPIO lines, the simulation
// simulated ones, in the same order and at the same rate (once per control cycle), so a simulated
// run sees the filter's lag, the low-pass and the debounce delay the robot sees.
// Plain C++ (no devices, no MuJoCo); nothing allocates.
#pragma once

#include <array>

namespace stride::sensing {

struct PitchFilterParams {
  double kp_per_s = 2.0;    ///< proportional gain on the accelerometer's pitch error
  double ki_per_s2 = 0.05;  ///< integral gain: tracks the residual gyro bias
  /// Accelerometer samples are used only when | |a| - g | is below this: it drops saturated or
  /// broken samples, not the accelerations of walking (dropping those biases the pitch).
  double accel_gate_mps2 = 20.0;
  double gravity_mps2 = 9.81;
};

/// A planar Mahony filter (a complementary filter with integral action) for the pitch about +y
/// (positive = nose down-forward, as MuJoCo's +y rotation): the gyro y is integrated, and the
/// error to the accelerometer's gravity direction (the cross product of the two directions, in
/// units of g) corrects it through a PI term. Walking's accelerations are not gated out: they
/// average to zero over a step, and the low proportional gain averages them.
class PitchFilter {
 public:
  explicit PitchFilter(const PitchFilterParams& p) : p_(p) {}
  /// Starts from the accelerometer's pitch (the robot is held still at start).
  void reset(const std::array<double, 3>& accel_mps2);
  /// One step of dt_s; gyro_y with the calibration bias already removed.
  double update(const std::array<double, 3>& accel_mps2, double gyro_y_radps, double dt_s);
  double pitch_rad() const { return pitch_; }
  double bias_radps() const { return bias_; }
  static double accel_pitch(const std::array<double, 3>& accel_mps2);

 private:
  PitchFilterParams p_;
  double pitch_ = 0.0;
  double bias_ = 0.0;
};

/// Boom yaw rate -> forward speed of the robot along its circular track: v = sign * r * yaw rate,
/// with r the boom radius of the robot description, then a first-order low-pass.
class BoomSpeed {
 public:
  BoomSpeed(double radius_m, double sign, double lowpass_hz)
      : radius_m_(radius_m), sign_(sign), lowpass_hz_(lowpass_hz) {}
  double update(double yaw_rate_radps, double dt_s);
  double speed_mps() const { return speed_; }

 private:
  double radius_m_, sign_, lowpass_hz_;
  double speed_ = 0.0;
  bool first_ = true;
};

/// A pressed/released state that changes only after the raw input has held its new value for
/// debounce_s (both edges). The first sample is taken as is.
class Debouncer {
 public:
  explicit Debouncer(double debounce_s) : debounce_s_(debounce_s) {}
  bool update(bool raw, double t_s);
  bool state() const { return state_; }

 private:
  double debounce_s_;
  bool started_ = false;
  bool state_ = false;
  bool candidate_ = false;
  double since_s_ = 0.0;
};

}  // namespace stride::sensing
