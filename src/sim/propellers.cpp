#include "sim/propellers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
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

namespace {

// The most a schedule may ask at t (just before t with `before`): its level, a random one's
// maximum. Piecewise linear in t, with jumps only at its start and at a pulse's or random
// stretch's end.
double peak_at(const DisturbanceSchedule& s, double t, bool before) {
  if (before ? t <= s.start_s : t < s.start_s) return 0.0;
  using Type = DisturbanceSchedule::Type;
  switch (s.type) {
    case Type::kStep:
      return s.magnitude_N;
    case Type::kRamp:
      return s.request_N(t, {});  // continuous after the start
    case Type::kPulse: {
      const double end = s.start_s + s.duration_s;
      return (before ? t <= end : t < end) ? s.magnitude_N : 0.0;
    }
    case Type::kRandom:
      return (before ? t <= s.end_s : t < s.end_s) ? s.magnitude_N : 0.0;
  }
  return 0.0;
}

std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", t);
  return buf;
}

// The schedules of one propeller add up (DisturbanceRig::step). Each alone was checked against
// the rig; their sum is piecewise linear between the instants where one starts or ends, so its
// largest value is at one of them or just before one: checking those finds every overlap the
// rig cannot push. A random schedule counts with its maximum, which a level may reach in any
// period.
void check_overlaps(const config::Section& sim, const std::vector<DisturbanceSchedule>& all,
                    const model::RigDescription& rig, model::PropellerAxis axis) {
  std::vector<std::size_t> mine;
  std::vector<double> instants;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i].axis != axis) continue;
    mine.push_back(i);
    const DisturbanceSchedule& s = all[i];
    instants.push_back(s.start_s);
    if (s.type == DisturbanceSchedule::Type::kRamp || s.type == DisturbanceSchedule::Type::kRandom)
      instants.push_back(s.end_s);
    if (s.type == DisturbanceSchedule::Type::kPulse) instants.push_back(s.start_s + s.duration_s);
  }
  if (mine.size() < 2) return;
  std::sort(instants.begin(), instants.end());
  const double direction = rig.propeller(axis).direction;
  for (const double t : instants) {
    for (const bool before : {true, false}) {
      double sum = 0.0;
      std::string items;
      bool random = false;
      int count = 0;
      for (const std::size_t i : mine) {
        const double f = peak_at(all[i], t, before);
        if (f == 0.0) continue;
        sum += f;
        ++count;
        items += (items.empty() ? "" : " + ") + std::to_string(i);
        random = random || all[i].type == DisturbanceSchedule::Type::kRandom;
      }
      if (count < 2 || sum * direction <= rig.thrust_curve.reachable_N()) continue;
      char total[32];
      std::snprintf(total, sizeof total, "%g N", sum);
      sim.fail("disturbances", "schedules " + items + " on the " + model::propeller_name(axis) +
                                   " propeller add up to " + (random ? "as much as " : "") + total +
                                   (before ? " just before t = " : " at t = ") + seconds(t) +
                                   (random ? " (a random schedule at its maximum)" : "") +
                                   ", beyond its thrust (" + rig.thrust_curve.describe_top() + ")");
    }
  }
}

}  // namespace

std::vector<DisturbanceSchedule> parse_disturbance_schedules(const config::Section& sim,
                                                             const model::RigDescription& rig) {
  std::vector<DisturbanceSchedule> schedules;
  for (const auto& d : sim.list("disturbances")) {
    DisturbanceSchedule sc;
    sc.axis = d.choice("propeller", {"horizontal", "vertical"}) == "horizontal"
                  ? model::PropellerAxis::kHorizontal
                  : model::PropellerAxis::kVertical;
    const std::string type = d.choice("type", {"step", "ramp", "pulse", "random"});
    sc.start_s = d.number("start_s", 0.0, 36000.0);
    // The range only keeps nonsense out; what the rig can push is checked below against the rig.
    sc.magnitude_N = d.number("magnitude_N", -10000.0, 10000.0);
    const std::string problem = rig.request_problem(sc.axis, sc.magnitude_N);
    if (!problem.empty()) d.fail("magnitude_N", problem);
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
  for (int a = 0; a < model::kNumPropellers; ++a) {
    check_overlaps(sim, schedules, rig, static_cast<model::PropellerAxis>(a));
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
