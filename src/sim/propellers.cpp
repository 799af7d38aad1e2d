#include "sim/propellers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace stride::sim {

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

std::vector<DisturbanceSchedule> parse_disturbance_schedules(const config::Section& sim) {
  std::vector<DisturbanceSchedule> schedules;
  for (const auto& d : sim.list("disturbances")) {
    DisturbanceSchedule sc;
    sc.axis = d.choice("propeller", {"horizontal", "vertical"}) == "horizontal"
                  ? model::PropellerAxis::kHorizontal
                  : model::PropellerAxis::kVertical;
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
    schedules.push_back(sc);
  }
  return schedules;
}

DisturbanceRig::DisturbanceRig(const model::RigDescription& rig,
                               std::vector<DisturbanceSchedule> schedules, std::uint64_t seed)
    : rig_(rig), schedules_(std::move(schedules)) {
  std::mt19937_64 rng(seed);
  for (const auto& s : schedules_) {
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
  for (const auto& s : schedules_) t = std::isnan(t) ? s.start_s : std::min(t, s.start_s);
  return t;
}

void DisturbanceRig::step(double t_s, double dt_s) {
  const model::ThrustCurve& curve = rig_.thrust_curve;
  for (int a = 0; a < model::kNumPropellers; ++a) {
    double request = 0.0;
    for (std::size_t i = 0; i < schedules_.size(); ++i) {
      if (static_cast<int>(schedules_[i].axis) == a) {
        request += schedules_[i].request_N(t_s, random_levels_[i]);
      }
    }
    PropellerState& st = state_[a];
    const model::PropellerDescription& pp = rig_.propellers[a];
    st.request_N = request;
    // A propeller pushes one way only: requests against its mounting give no thrust.
    const double along = request * pp.direction;
    if (along <= 0.0) {
      st.throttle = 0;
    } else {
      st.throttle = static_cast<int>(std::clamp(std::lround(curve.throttle_for(along)),
                                                static_cast<long>(model::kDshotThrottleMin),
                                                static_cast<long>(model::kDshotThrottleMax)));
    }
    const double target = st.throttle == 0 ? 0.0 : curve.thrust(st.throttle);
    const double alpha =
        pp.time_constant_s > 0.0 ? 1.0 - std::exp(-dt_s / pp.time_constant_s) : 1.0;
    st.thrust_N += alpha * (target - st.thrust_N);
    st.force_N = pp.direction * st.thrust_N;
  }
}

}  // namespace stride::sim
