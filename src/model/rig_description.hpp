// RigDescription: the disturbance rig as config/rig/default.yaml describes it, as plain data. Two
// propellers on the boom, one thrusting along the track (x) and one vertically (z), each a
// brushless motor on a DShot ESC with a thrust curve, a spin-up lag and a mounting direction. One
// description for the simulated rig (sim/propellers) and the real one (hw/propeller_client, the
// propeller node), so that a push in simulation is what the Arduino Uno sends on the boom.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "config/config.hpp"

namespace stride::model {

/// The lowest DShot throttle command: 0..47 are DShot commands (motor stop, beeps, settings).
inline constexpr int kDshotThrottleMin = 48;
/// The highest DShot throttle command (11 bits).
inline constexpr int kDshotThrottleMax = 2047;

/// DShot throttle (kDshotThrottleMin..kDshotThrottleMax) to thrust, piecewise linear through
/// measured points.
struct ThrustCurve {
  std::vector<double> throttle;  ///< increasing DShot values
  std::vector<double> thrust_N;  ///< thrust at each, non-decreasing
  /// Thrust at a (real-valued) throttle; 0 below kDshotThrottleMin (DShot commands, no thrust).
  double thrust(double throttle_value) const;
  /// Smallest throttle (real-valued) that gives `thrust_N` (clamped to the curve's range).
  double throttle_for(double thrust_N) const;
  double max_thrust_N() const { return thrust_N.back(); }
  /// The largest request the rig meets: the curve's top plus the half throttle count every request
  /// is rounded by (a request is sent as a whole DShot value), so the top itself as printed
  /// (12.47 N for 12.4693) is still a request the rig can meet.
  double reachable_N() const;
  /// "12.47 N at full throttle, rig.thrust_curve": the top of the curve for messages.
  std::string describe_top() const;
};

/// The rig's propellers, as indices into RigDescription::propellers.
enum class PropellerAxis : std::uint8_t { kHorizontal = 0, kVertical = 1 };
inline constexpr int kNumPropellers = 2;
/// "horizontal" / "vertical": the propeller's key under `rig`, and its name in messages.
const char* propeller_name(PropellerAxis a);

struct PropellerDescription {
  double direction = 1.0;         ///< +1: thrust along +x (+z), -1: mounted the other way
  double time_constant_s = 0.05;  ///< first-order spin-up lag of motor + propeller
};

/// The whole rig. Both propellers share one thrust curve (same motor, ESC and propeller): the
/// propeller firmware takes one curve (PropellerConfig).
struct RigDescription {
  ThrustCurve thrust_curve;
  std::array<PropellerDescription, kNumPropellers> propellers;  ///< by PropellerAxis

  const PropellerDescription& propeller(PropellerAxis a) const {
    return propellers[static_cast<int>(a)];
  }
  /// Why the rig cannot push `force_N` (signed along the axis: +x, +z) with propeller `a`, or ""
  /// if it can: a force against the propeller's mounting, or beyond its thrust curve. One clause
  /// naming the rig's limit and the key that sets it, for the config errors of the scheduled
  /// pushes (sim/propellers) and the propeller node's report of a request it cannot meet.
  std::string request_problem(PropellerAxis a, double force_N) const;
};

/// Reads and validates the `rig` section of a config (thrust curve: at least two points, throttle
/// whole DShot values increasing, thrust non-decreasing; direction 1 or -1). Throws
/// config::ConfigError naming file and key.
RigDescription parse_rig_description(const config::Section& rig);

}  // namespace stride::model
