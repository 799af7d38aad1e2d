#include "sim/propellers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace stride::sim {
namespace {

constexpr double kGramForceN = 9.80665e-3;

double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const std::size_t i = static_cast<std::size_t>(it - xs.begin()) - 1;
  const double f = (x - xs[i]) / (xs[i + 1] - xs[i]);
  return ys[i] + f * (ys[i + 1] - ys[i]);
}

}  // namespace

double ThrustCurve::thrust(double throttle_value) const {
  if (throttle_value < kDshotMin) return 0.0;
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

double DisturbanceSchedule::request_N(double t, const std::vector<double>& levels) const {
  if (t < start_s) return 0.0;
  switch (type) {
    case Type::kStep:
      return magnitude_N;
    case Type::kRamp:
      return end_s > start_s ? magnitude_N * std::min(1.0, (t - start_s) / (end_s - start_s))
                             : magnitude_N;
    case Type::kPulse:
      return t < start_s + duration_s ? magnitude_N : 0.0;
    case Type::kRandom: {
      if (t >= end_s || levels.empty()) return 0.0;
      const auto k = static_cast<std::size_t>((t - start_s) / period_s);
      return levels[std::min(k, levels.size() - 1)];
    }
  }
  return 0.0;
}

DisturbanceParams parse_disturbance_params(const config::Section& sim) {
  DisturbanceParams p;
  const auto pr = sim.child("propellers");
  const auto curve = pr.child("thrust_curve");
  const auto throttle = curve.numbers("throttle", 2, kDshotMin, kDshotMax);
  const auto thrust_gf = curve.numbers("thrust_gf", 2, 0.0, 20000.0);
  if (throttle[1] <= throttle[0]) curve.fail("throttle", "must increase");
  if (thrust_gf[1] < thrust_gf[0]) curve.fail("thrust_gf", "must not decrease");
  p.curve.throttle = throttle;
  for (double g : thrust_gf) p.curve.thrust_N.push_back(g * kGramForceN);
  const char* names[2] = {"horizontal", "vertical"};
  for (int a = 0; a < 2; ++a) {
    const auto s = pr.child(names[a]);
    const double dir = s.number("direction", -1.0, 1.0);
    if (dir != 1.0 && dir != -1.0) s.fail("direction", "must be 1 or -1");
    p.propellers[a].direction = dir;
    p.propellers[a].time_constant_s = s.number("time_constant_s", 0.0, 2.0);
  }
  for (const auto& d : sim.list("disturbances")) {
    DisturbanceSchedule sc;
    sc.axis = d.choice("propeller", {"horizontal", "vertical"}) == "horizontal"
                  ? PropellerAxis::kHorizontal
                  : PropellerAxis::kVertical;
    const std::string type = d.choice("type", {"step", "ramp", "pulse", "random"});
    sc.start_s = d.number("start_s", 0.0, 36000.0);
    sc.magnitude_N = d.number("magnitude_N", -50.0, 50.0);
    if (type == "step") {
      sc.type = DisturbanceSchedule::Type::kStep;
    } else if (type == "ramp") {
      sc.type = DisturbanceSchedule::Type::kRamp;
      sc.end_s = d.number("end_s", sc.start_s, 36000.0);
    } else if (type == "pulse") {
      sc.type = DisturbanceSchedule::Type::kPulse;
      sc.duration_s = d.number("duration_s", 0.0, 3600.0);
    } else {
      sc.type = DisturbanceSchedule::Type::kRandom;
      sc.end_s = d.number("end_s", sc.start_s, 36000.0);
      sc.period_s = d.number("period_s", 0.01, 60.0);
    }
    p.schedules.push_back(sc);
  }
  return p;
}

DisturbanceRig::DisturbanceRig(const DisturbanceParams& params, std::uint64_t seed)
    : params_(params) {
  std::mt19937_64 rng(seed);
  for (const auto& s : params_.schedules) {
    std::vector<double> levels;
    if (s.type == DisturbanceSchedule::Type::kRandom) {
      const auto n = static_cast<std::size_t>(std::ceil((s.end_s - s.start_s) / s.period_s));
      // Uniform levels between 0 and the magnitude, drawn from raw 64-bit output so the sequence
      // does not depend on the standard library's distribution implementation.
      for (std::size_t i = 0; i < n; ++i) {
        levels.push_back(s.magnitude_N * static_cast<double>(rng() >> 11) * 0x1.0p-53);
      }
    }
    random_levels_.push_back(std::move(levels));
  }
}

double DisturbanceRig::first_start_s() const {
  double t = std::numeric_limits<double>::quiet_NaN();
  for (const auto& s : params_.schedules) t = std::isnan(t) ? s.start_s : std::min(t, s.start_s);
  return t;
}

void DisturbanceRig::step(double t_s, double dt_s) {
  for (int a = 0; a < 2; ++a) {
    double request = 0.0;
    for (std::size_t i = 0; i < params_.schedules.size(); ++i) {
      if (static_cast<int>(params_.schedules[i].axis) == a) {
        request += params_.schedules[i].request_N(t_s, random_levels_[i]);
      }
    }
    PropellerState& st = state_[a];
    const PropellerParams& pp = params_.propellers[a];
    st.request_N = request;
    // A propeller pushes one way only: requests against its mounting give no thrust.
    const double along = request * pp.direction;
    if (along <= 0.0) {
      st.throttle = 0;
    } else {
      st.throttle =
          static_cast<int>(std::clamp(std::lround(params_.curve.throttle_for(along)),
                                      static_cast<long>(kDshotMin), static_cast<long>(kDshotMax)));
    }
    const double target = st.throttle == 0 ? 0.0 : params_.curve.thrust(st.throttle);
    const double alpha =
        pp.time_constant_s > 0.0 ? 1.0 - std::exp(-dt_s / pp.time_constant_s) : 1.0;
    st.thrust_N += alpha * (target - st.thrust_N);
    st.force_N = pp.direction * st.thrust_N;
  }
}

}  // namespace stride::sim
