#include "model/rig_description.hpp"

#include <algorithm>
#include <string>

namespace stride::model {
namespace {

// Thrust is measured with a scale in grams: the curve is configured in gram-force.
constexpr double kGramForceN = 9.80665e-3;

double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const std::size_t i = static_cast<std::size_t>(it - xs.begin()) - 1;
  const double f = (x - xs[i]) / (xs[i + 1] - xs[i]);
  return ys[i] + f * (ys[i + 1] - ys[i]);
}

ThrustCurve thrust_curve(const config::Section& rig) {
  const std::vector<config::Section> points = rig.list("thrust_curve");
  if (points.size() < 2) {
    rig.fail("thrust_curve", "needs at least 2 points ({throttle, thrust_gf}), got " +
                                 std::to_string(points.size()));
  }
  ThrustCurve c;
  double previous_thrust_gf = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const config::Section& p = points[i];
    // Whole DShot values: the firmware sends integers, so the simulated rig interpolates at the
    // same throttles the real one does.
    const int throttle = p.integer("throttle", kDshotThrottleMin, kDshotThrottleMax);
    const double thrust_gf = p.number("thrust_gf", 0.0, 20000.0);
    if (i > 0 && throttle <= c.throttle.back()) {
      p.fail("throttle", "must increase: " + std::to_string(throttle) +
                             " is not above the previous point's " +
                             std::to_string(static_cast<int>(c.throttle.back())));
    }
    if (i > 0 && thrust_gf < previous_thrust_gf) {
      p.fail("thrust_gf", "must not decrease along the curve: " + std::to_string(thrust_gf) +
                              " is below the previous point's " +
                              std::to_string(previous_thrust_gf));
    }
    previous_thrust_gf = thrust_gf;
    c.throttle.push_back(throttle);
    c.thrust_N.push_back(thrust_gf * kGramForceN);
  }
  return c;
}

PropellerDescription propeller(const config::Section& s) {
  PropellerDescription p;
  p.direction = s.number("direction", -1.0, 1.0);
  if (p.direction != 1.0 && p.direction != -1.0) s.fail("direction", "must be 1 or -1");
  p.time_constant_s = s.number("time_constant_s", 0.0, 2.0);
  return p;
}

}  // namespace

double ThrustCurve::thrust(double throttle_value) const {
  if (throttle_value < kDshotThrottleMin) return 0.0;
  return interpolate(throttle, thrust_N, throttle_value);
}

double ThrustCurve::throttle_for(double thrust_value) const {
  if (thrust_value <= thrust_N.front()) return throttle.front();
  if (thrust_value >= thrust_N.back()) return throttle.back();
  // thrust_N is non-decreasing: invert on the first segment that reaches the value.
  for (std::size_t i = 0; i + 1 < thrust_N.size(); ++i) {
    if (thrust_value <= thrust_N[i + 1] && thrust_N[i + 1] > thrust_N[i]) {
      const double f = (thrust_value - thrust_N[i]) / (thrust_N[i + 1] - thrust_N[i]);
      return throttle[i] + f * (throttle[i + 1] - throttle[i]);
    }
  }
  return throttle.back();
}

RigDescription parse_rig_description(const config::Section& rig) {
  RigDescription r;
  r.thrust_curve = thrust_curve(rig);
  r.propellers[static_cast<int>(PropellerAxis::kHorizontal)] = propeller(rig.child("horizontal"));
  r.propellers[static_cast<int>(PropellerAxis::kVertical)] = propeller(rig.child("vertical"));
  return r;
}

}  // namespace stride::model
