// The overrides that switch off the simulation's per-seed calibration errors (encoder zero
// offsets and IMU biases, docs/simulation.md "Fidelity") and nothing else: noise, bounce, the
// host's filters and the motors' physics stay on. For tests of a controller's own tracking.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace stride::test {

inline const std::vector<std::pair<std::string, std::string>>& ExactCalibrationSets() {
  static const std::vector<std::pair<std::string, std::string>> kSets = {
      {"robot.sensors.encoder_zero_offset_std_rad", "0"},
      {"robot.sensors.pelvis_imu.gyro_bias_std_radps", "0"},
      {"robot.sensors.pelvis_imu.accel_bias_std_mps2", "[0, 0, 0]"},
      {"robot.sensors.boom_imu.gyro_bias_std_radps", "0"}};
  return kSets;
}

}  // namespace stride::test
