// The disturbance rig: two propellers on the boom, one pushing along the track (x) and one
// vertically (z), each a DShot-driven brushless motor with a thrust curve and a first-order
// spin-up lag. Scheduled force requests (step, ramp, pulse, random) become DShot throttle values
// as the Arduino Uno would send them, and the thrust that results is applied to the pelvis at the
// boom's pitch axis (the boom carries it there, so it makes no pitch torque).
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "config/config.hpp"

namespace stride::sim {

/// DShot throttle (48..2047) to thrust, piecewise linear through measured points.
struct ThrustCurve {
  std::vector<double> throttle;  ///< increasing DShot values
  std::vector<double> thrust_N;  ///< thrust at each, non-decreasing
  double thrust(double throttle_value) const;
  /// Smallest throttle (real-valued) that gives `thrust_N` (clamped to the curve's range).
  double throttle_for(double thrust_N) const;
  double max_thrust_N() const { return thrust_N.back(); }
};

inline constexpr int kDshotMin = 48;  ///< lowest throttle command (0..47 are DShot commands)
inline constexpr int kDshotMax = 2047;

enum class PropellerAxis : std::uint8_t { kHorizontal = 0, kVertical = 1 };

struct PropellerParams {
  double direction = 1.0;         ///< +1: thrust along +x (+z), -1: mounted the other way
  double time_constant_s = 0.05;  ///< spin-up lag of motor + propeller
};

/// One scheduled force request on one propeller (N along the axis, signed like the axis).
struct DisturbanceSchedule {
  enum class Type : std::uint8_t { kStep, kRamp, kPulse, kRandom };
  PropellerAxis axis = PropellerAxis::kHorizontal;
  Type type = Type::kStep;
  double start_s = 0.0;
  double magnitude_N = 0.0;  ///< step/pulse level, ramp end level, random maximum
  double end_s = 0.0;        ///< ramp: reaches magnitude then; random: stops then
  double duration_s = 0.0;   ///< pulse length
  double period_s = 0.1;     ///< random: a new level this often
  /// The requested force at time t (random levels come from `levels`, one per period).
  double request_N(double t_s, const std::vector<double>& levels) const;
};

struct DisturbanceParams {
  ThrustCurve curve;
  std::array<PropellerParams, 2> propellers;  ///< by PropellerAxis
  std::vector<DisturbanceSchedule> schedules;
};

/// Reads `sim.propellers` and `sim.disturbances`.
DisturbanceParams parse_disturbance_params(const config::Section& sim);

/// What the rig does this instant.
struct PropellerState {
  double request_N = 0.0;  ///< scheduled force along the axis
  int throttle = 0;        ///< DShot value sent (0 = motor stopped)
  double thrust_N = 0.0;   ///< thrust magnitude produced (after the lag)
  double force_N = 0.0;    ///< signed force on the robot along the axis
};

class DisturbanceRig {
 public:
  DisturbanceRig(const DisturbanceParams& params, std::uint64_t seed);
  /// Advances the rig to time t_s by dt_s (one physics step).
  void step(double t_s, double dt_s);
  const PropellerState& state(PropellerAxis a) const { return state_[static_cast<int>(a)]; }
  bool active() const { return !params_.schedules.empty(); }
  /// Earliest start of any schedule (NaN if none).
  double first_start_s() const;

 private:
  DisturbanceParams params_;
  std::array<PropellerState, 2> state_{};
  std::vector<std::vector<double>> random_levels_;  // per schedule, drawn at construction
};

}  // namespace stride::sim
