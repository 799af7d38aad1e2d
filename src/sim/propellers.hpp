// The simulated disturbance rig: the rig description's two propellers on the boom
// (model/rig_description: one pushing along the track (x), one vertically (z), each a DShot-driven
// brushless motor with a thrust curve and a first-order spin-up lag). Scheduled force requests
// (`sim.disturbances`: step, ramp, pulse, random) become DShot throttle values as the Arduino Uno
// would send them, and the thrust that results is applied to the pelvis at the boom's pitch axis
// (the boom carries it there, so it makes no pitch torque).
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "model/rig_description.hpp"

namespace stride::sim {

/// One scheduled force request on one propeller (N along the axis, signed like the axis).
struct DisturbanceSchedule {
  enum class Type : std::uint8_t { kStep, kRamp, kPulse, kRandom };
  model::PropellerAxis axis = model::PropellerAxis::kHorizontal;
  Type type = Type::kStep;
  double start_s = 0.0;
  double magnitude_N = 0.0;  ///< step/pulse level, ramp end level, random maximum
  double end_s = 0.0;        ///< ramp: reaches magnitude then; random: stops then
  double duration_s = 0.0;   ///< pulse length
  double period_s = 0.1;     ///< random: a new level this often
  /// The requested force at time t (random levels come from `levels`, one per period).
  double request_N(double t_s, const std::vector<double>& levels) const;
};

/// Reads `sim.disturbances` (the pushes a simulated run schedules) and checks them against the
/// rig that pushes them: each schedule's magnitude (a ramp's end level, a random one's maximum)
/// must push the way its propeller is mounted and stay within the thrust curve, and so must the
/// schedules of one propeller where they overlap (a random one counted at its maximum). Throws
/// config::ConfigError naming the key and the rig's limit (model::RigDescription::request_problem).
std::vector<DisturbanceSchedule> parse_disturbance_schedules(const config::Section& sim,
                                                             const model::RigDescription& rig);

/// What the rig does this instant.
struct PropellerState {
  double request_N = 0.0;  ///< scheduled force along the axis
  int throttle = 0;        ///< DShot value sent (0 = motor stopped)
  double thrust_N = 0.0;   ///< thrust magnitude produced (after the lag)
  double force_N = 0.0;    ///< signed force on the robot along the axis
};

class DisturbanceRig {
 public:
  DisturbanceRig(const model::RigDescription& rig, std::vector<DisturbanceSchedule> schedules,
                 std::uint64_t seed);
  /// Advances the rig to time t_s by dt_s (one physics step).
  void step(double t_s, double dt_s);
  const PropellerState& state(model::PropellerAxis a) const { return state_[static_cast<int>(a)]; }
  bool active() const { return !schedules_.empty(); }
  /// Earliest start of any schedule (NaN if none).
  double first_start_s() const;

 private:
  model::RigDescription rig_;
  std::vector<DisturbanceSchedule> schedules_;
  std::array<PropellerState, model::kNumPropellers> state_{};
  std::vector<std::vector<double>> random_levels_;  // per schedule, drawn at construction
};

}  // namespace stride::sim
