#include "model/rig_description.hpp"

#include <algorithm>
#include <cstdio>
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

double ThrustCurve::reachable_N() const {
  const std::size_t n = thrust_N.size();
  if (n < 2) return n == 1 ? thrust_N.back() : 0.0;
  const double per_count =
      (thrust_N[n - 1] - thrust_N[n - 2]) / (throttle[n - 1] - throttle[n - 2]);
  return thrust_N.back() + 0.5 * per_count;
}

std::string ThrustCurve::describe_top() const {
  char buf[96];
  // A curve measured below full throttle ends where it was measured: the rig stops there too.
  if (throttle.back() >= kDshotThrottleMax) {
    std::snprintf(buf, sizeof buf, "%.4g N at full throttle, rig.thrust_curve", max_thrust_N());
  } else {
    std::snprintf(buf, sizeof buf, "%.4g N at throttle %.0f, the top of rig.thrust_curve",
                  max_thrust_N(), throttle.back());
  }
  return buf;
}

const char* propeller_name(PropellerAxis a) {
  return a == PropellerAxis::kHorizontal ? "horizontal" : "vertical";
}

std::string RigDescription::request_problem(PropellerAxis a, double force_N) const {
  const std::string name = propeller_name(a);
  const char* axis = a == PropellerAxis::kHorizontal ? "x" : "z";
  const double direction = propeller(a).direction;
  char force[32];
  std::snprintf(force, sizeof force, "%g N", force_N);
  const double along = force_N * direction;
  if (along < 0.0) {
    const char* with = direction > 0.0 ? "+" : "-";
    const char* against = direction > 0.0 ? "-" : "+";
    return std::string(force) + " pushes against the " + name + " propeller's mounting (rig." +
           name + ".direction " + (direction > 0.0 ? "1" : "-1") + " thrusts " + with + axis +
           " only); mount it the other way round (rig." + name +
           ".direction: " + (direction > 0.0 ? "-1" : "1") + ") to push " + against + axis;
  }
  if (!(along <= thrust_curve.reachable_N())) {
    return std::string(force) + " is beyond the " + name + " propeller's thrust (" +
           thrust_curve.describe_top() + ")";
  }
  return "";
}

RigDescription parse_rig_description(const config::Section& rig) {
  RigDescription r;
  r.thrust_curve = thrust_curve(rig);
  r.propellers[static_cast<int>(PropellerAxis::kHorizontal)] = propeller(rig.child("horizontal"));
  r.propellers[static_cast<int>(PropellerAxis::kVertical)] = propeller(rig.child("vertical"));
  return r;
}

}  // namespace stride::model
