// Sensor fusion of the hardware back-end: the pelvis pitch from the pelvis IMU, and the forward
// speed from the boom IMU's yaw rate.
#pragma once

#include <array>

namespace stride::hw {

struct PitchFilterParams {
  double kp_per_s = 2.0;         ///< proportional gain on the accelerometer's pitch error
  double ki_per_s2 = 0.05;       ///< integral gain: tracks the residual gyro bias
  double accel_gate_mps2 = 2.0;  ///< accelerometer trusted only when | |a| - g | is below this
  double gravity_mps2 = 9.81;
};

/// A planar Mahony filter (a complementary filter with integral action) for the pitch about +y
/// (positive = nose down-forward, as MuJoCo's +y rotation): the gyro y is integrated, and the
/// error to the accelerometer's gravity direction, atan2(-a_x, a_z), corrects it through a PI
/// term. Impacts while walking are kept out by gating on the accelerometer's magnitude.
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

}  // namespace stride::hw
