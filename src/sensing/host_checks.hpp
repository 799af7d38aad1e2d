// The host's fault checks on what its sensors report, shared by both back-ends: HardwareRobot
// latches a fault on them (link_ok false, stop commands from then on), and the simulation runs the
// very same checks on its simulated sensors, so a fault injected in simulation is detected (or
// missed) exactly as the robot's host would detect (or miss) it. Plain C++; nothing allocates
// unless a check fails (the reason is text for the operator).
#pragma once

#include <array>
#include <span>
#include <string>

#include "core/types.hpp"

namespace stride::sensing {

/// What a plausible observation stays within (hw.safety, sim.host_checks).
struct PlausibilityLimits {
  std::array<double, kNumJoints> joint_min_rad{};  ///< the robot description's joint ranges
  std::array<double, kNumJoints> joint_max_rad{};
  double joint_range_margin_rad = 0.5;  ///< beyond range + margin: the zero was lost
  double max_joint_speed_radps = 30.0;  ///< faster: a broken encoder or estimator
};

/// False, with why (one line), when a joint angle is outside its range + margin or non-finite, a
/// joint speed is above the limit or non-finite, or an IMU value (pitch, pitch rate,
/// accelerometer, boom speed) is non-finite. The checks run in that order and the first failure
/// names itself.
bool plausible(const Observation& obs, const PlausibilityLimits& limits, std::string& why);

/// The chip's output saturates at its full-scale range; a reading this close to it is no longer a
/// measurement.
inline constexpr double kGyroSaturationFraction = 0.98;
/// True when any axis reads beyond kGyroSaturationFraction of range_radps (or is NaN: a NaN
/// reading is caught by plausible(), not here).
bool gyro_saturated(std::span<const double> gyro_radps, double range_radps);

/// Consecutive failed reads of one device: a single failure is a glitch the host bridges with the
/// last value, max_failed in a row is a lost device.
class FailedReads {
 public:
  explicit FailedReads(int max_failed) : max_(max_failed) {}
  /// A failed read; true once max_failed reads in a row have failed.
  bool fail() { return ++count_ >= max_; }
  void ok() { count_ = 0; }
  int count() const { return count_; }

 private:
  int max_;
  int count_ = 0;
};

}  // namespace stride::sensing
