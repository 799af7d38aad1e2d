#include "sensing/host_checks.hpp"

#include <cmath>
#include <cstdio>

namespace stride::sensing {
namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

bool plausible(const Observation& obs, const PlausibilityLimits& limits, std::string& why) {
  for (int j = 0; j < kNumJoints; ++j) {
    const double q = obs.joint_position_rad[j], qd = obs.joint_velocity_radps[j];
    if (!std::isfinite(qd)) {
      why = std::string(kJointNames[j]) + " velocity is NaN (firmware estimator invalid)";
      return false;
    }
    if (!std::isfinite(q) || q < limits.joint_min_rad[j] - limits.joint_range_margin_rad ||
        q > limits.joint_max_rad[j] + limits.joint_range_margin_rad) {
      why = std::string(kJointNames[j]) + " angle " + fmt("%.3f rad", q) +
            " outside its range + margin (zero lost?)";
      return false;
    }
    if (std::abs(qd) > limits.max_joint_speed_radps) {
      why = std::string(kJointNames[j]) + " speed " + fmt("%.1f rad/s", qd) + " implausible";
      return false;
    }
  }
  const double vals[] = {obs.pelvis_pitch_rad,     obs.pelvis_pitch_rate_radps,
                         obs.pelvis_accel_mps2[0], obs.pelvis_accel_mps2[1],
                         obs.pelvis_accel_mps2[2], obs.boom_forward_speed_mps};
  for (double v : vals) {
    if (!std::isfinite(v)) {
      why = "IMU value is NaN";
      return false;
    }
  }
  return true;
}

bool gyro_saturated(std::span<const double> gyro_radps, double range_radps) {
  for (double w : gyro_radps) {
    if (std::abs(w) > kGyroSaturationFraction * range_radps) return true;
  }
  return false;
}

}  // namespace stride::sensing
