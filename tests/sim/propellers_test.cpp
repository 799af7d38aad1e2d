// The simulated disturbance rig (sim/propellers) on the shipped rig description: DShot throttle of
// a force request, the motors' first-order spin-up lag, the schedule shapes and the parsing of
// sim.disturbances. The thrust curve itself and the parsing of `rig`: tests/model.
#include "sim/propellers.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "model/rig_description.hpp"
#include "sim/sim_params.hpp"

namespace stride::sim {
namespace {

using model::PropellerAxis;
using ::testing::HasSubstr;

constexpr double kGramForceN = 9.80665e-3;
constexpr double kDt = 0.0005;  // config/sim/default.yaml physics.timestep_s

const std::filesystem::path kSimDefault =
    std::filesystem::path(STRIDE_CONFIG_DIR) / "sim" / "default.yaml";
const std::filesystem::path kRigDefault =
    std::filesystem::path(STRIDE_CONFIG_DIR) / "rig" / "default.yaml";

/// What a DisturbanceRig is built from.
struct RigSetup {
  model::RigDescription rig;
  std::vector<DisturbanceSchedule> schedules;
};

/// config/rig/default.yaml, and the schedules of config/sim/default.yaml (the sim tree at the
/// root) with `disturbances` replaced.
model::RigDescription DefaultRig() {
  return model::parse_rig_description(config::Config::load_file(kRigDefault).section(""));
}

RigSetup DefaultWith(const std::string& disturbances) {
  config::Config sim = config::Config::load_file(kSimDefault);
  sim.set("disturbances", disturbances);
  const model::RigDescription rig = DefaultRig();
  return {rig, parse_disturbance_schedules(sim.section(""), rig)};
}

/// One step schedule built directly, past the parser's checks against the rig: what the rig does
/// with a request it cannot meet.
DisturbanceSchedule Step(PropellerAxis axis, double magnitude_N) {
  DisturbanceSchedule s;
  s.axis = axis;
  s.magnitude_N = magnitude_N;
  return s;
}

/// A small `sim:` tree: one schedule given as a YAML flow map body.
std::string SimYaml(const std::string& schedule) {
  return "sim:\n"
         "  disturbances:\n" +
         (schedule.empty() ? std::string("    []\n") : "    - {" + schedule + "}\n");
}

/// Parses SimYaml(...) against `rig` (default: the shipped one) and then rejects unread keys, as
/// load_scenario does; returns the message of the ConfigError (empty if none was thrown).
std::string ParseError(const std::string& yaml, const model::RigDescription& rig = DefaultRig()) {
  try {
    config::Config c = config::Config::from_string(yaml, "test.yaml");
    (void)parse_disturbance_schedules(c.section("sim"), rig);
    c.check_all_used();
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

/// Steps the rig from t = 0 for `steps` physics steps; returns the horizontal state per step.
std::vector<PropellerState> StepRig(DisturbanceRig& rig, int steps, PropellerAxis axis) {
  std::vector<PropellerState> out;
  for (int k = 0; k < steps; ++k) {
    rig.step(k * kDt, kDt);
    out.push_back(rig.state(axis));
  }
  return out;
}

// --- The rig -----------------------------------------------------------------------------------

TEST(DisturbanceRig, DefaultConfigSchedulesNothing) {
  const RigSetup p = DefaultWith("[]");
  EXPECT_TRUE(p.schedules.empty());
  const DisturbanceRig rig(p.rig, p.schedules, 1);
  EXPECT_FALSE(rig.active());
  EXPECT_TRUE(std::isnan(rig.first_start_s()));
}

TEST(DisturbanceRig, StepOf3NSendsTheLinearDshotThrottle) {
  const RigSetup p =
      DefaultWith("[{propeller: horizontal, type: step, start_s: 0.1, magnitude_N: 3.0}]");
  DisturbanceRig rig(p.rig, p.schedules, 7);
  EXPECT_TRUE(rig.active());
  EXPECT_DOUBLE_EQ(rig.first_start_s(), 0.1);
  const int expected = static_cast<int>(std::lround(48.0 + 3.0 / (1271.51 * kGramForceN) * 1999.0));
  EXPECT_EQ(expected, 529);
  const auto h = StepRig(rig, 400, PropellerAxis::kHorizontal);
  for (int k = 0; k < 400; ++k) {
    const double t = k * kDt;
    if (t < 0.1 - 1e-9) {
      EXPECT_EQ(h[k].throttle, 0) << "t " << t;
      EXPECT_DOUBLE_EQ(h[k].request_N, 0.0);
      EXPECT_DOUBLE_EQ(h[k].force_N, 0.0);
    } else if (t > 0.1 + 1e-9) {
      EXPECT_EQ(h[k].throttle, expected) << "t " << t;
      EXPECT_DOUBLE_EQ(h[k].request_N, 3.0);
    }
  }
  // The vertical propeller is not scheduled.
  EXPECT_EQ(rig.state(PropellerAxis::kVertical).throttle, 0);
  EXPECT_DOUBLE_EQ(rig.state(PropellerAxis::kVertical).force_N, 0.0);
}

TEST(DisturbanceRig, ThrustFollowsAFirstOrderLag) {
  const RigSetup p =
      DefaultWith("[{propeller: horizontal, type: step, start_s: 0.0, magnitude_N: 3.0}]");
  DisturbanceRig rig(p.rig, p.schedules, 7);
  const double tau = p.rig.propellers[0].time_constant_s;
  const int per_tau = static_cast<int>(std::lround(tau / kDt));
  const auto h = StepRig(rig, 6 * per_tau, PropellerAxis::kHorizontal);
  const double target = p.rig.thrust_curve.thrust(h.front().throttle);
  EXPECT_NEAR(target, 3.0, 0.01);  // the DShot rounding: one count is 6 mN
  // Monotone rise towards the target, never past it.
  for (std::size_t k = 1; k < h.size(); ++k) {
    EXPECT_GE(h[k].thrust_N, h[k - 1].thrust_N);
    EXPECT_LE(h[k].thrust_N, target + 1e-12);
    EXPECT_DOUBLE_EQ(h[k].force_N, h[k].thrust_N);  // direction +1
  }
  auto after = [&](double n_tau) { return h[static_cast<std::size_t>(n_tau * per_tau) - 1]; };
  EXPECT_NEAR(after(1).thrust_N, (1.0 - std::exp(-1.0)) * target, 0.01 * target);
  EXPECT_NEAR(after(2).thrust_N, (1.0 - std::exp(-2.0)) * target, 0.01 * target);
  EXPECT_NEAR(after(5).thrust_N, target, 0.01 * target);
  EXPECT_LT(after(0.5).thrust_N, 0.5 * target);  // really lagging, not instantaneous
}

TEST(DisturbanceRig, ZeroTimeConstantIsInstantaneous) {
  RigSetup p = DefaultWith("[{propeller: vertical, type: step, start_s: 0.0, magnitude_N: 2.0}]");
  p.rig.propellers[1].time_constant_s = 0.0;
  DisturbanceRig rig(p.rig, p.schedules, 1);
  rig.step(0.0, kDt);
  const auto& v = rig.state(PropellerAxis::kVertical);
  EXPECT_NEAR(v.force_N, 2.0, 0.01);
  EXPECT_DOUBLE_EQ(v.thrust_N, p.rig.thrust_curve.thrust(v.throttle));
}

// The parser refuses such schedules (ParseDisturbances below); the rig itself still gives no
// thrust against a mounting, whatever reaches it.
TEST(DisturbanceRig, RequestAgainstTheMountingGivesNothing) {
  {
    DisturbanceRig rig(DefaultRig(), {Step(PropellerAxis::kHorizontal, -3.0)}, 1);
    for (const auto& s : StepRig(rig, 200, PropellerAxis::kHorizontal)) {
      EXPECT_DOUBLE_EQ(s.request_N, -3.0);
      EXPECT_EQ(s.throttle, 0);
      EXPECT_DOUBLE_EQ(s.thrust_N, 0.0);
      EXPECT_DOUBLE_EQ(s.force_N, 0.0);
    }
  }
  // Mounted backwards (direction -1): a push along -x works, one along +x does not.
  RigSetup p{DefaultRig(), {Step(PropellerAxis::kHorizontal, 3.0)}};
  p.rig.propellers[0].direction = -1.0;
  DisturbanceRig forward(p.rig, p.schedules, 1);
  for (const auto& s : StepRig(forward, 200, PropellerAxis::kHorizontal)) {
    EXPECT_EQ(s.throttle, 0);
    EXPECT_DOUBLE_EQ(s.force_N, 0.0);
  }
  p.schedules[0].magnitude_N = -3.0;
  DisturbanceRig backward(p.rig, p.schedules, 1);
  const auto h = StepRig(backward, 1000, PropellerAxis::kHorizontal);
  EXPECT_EQ(h.back().throttle, 529);
  EXPECT_GT(h.back().thrust_N, 2.9);
  EXPECT_DOUBLE_EQ(h.back().force_N, -h.back().thrust_N);
}

TEST(DisturbanceRig, RequestsAboveTheCurveSaturate) {
  DisturbanceRig rig(DefaultRig(), {Step(PropellerAxis::kHorizontal, 40.0)}, 1);
  rig.step(0.0, kDt);
  EXPECT_EQ(rig.state(PropellerAxis::kHorizontal).throttle, model::kDshotThrottleMax);
}

TEST(DisturbanceRig, SchedulesOnOneAxisAdd) {
  const RigSetup p = DefaultWith(
      "[{propeller: horizontal, type: step, start_s: 0.0, magnitude_N: 1.0},"
      " {propeller: horizontal, type: step, start_s: 0.05, magnitude_N: 2.0},"
      " {propeller: vertical, type: step, start_s: 0.2, magnitude_N: 1.5}]");
  DisturbanceRig rig(p.rig, p.schedules, 1);
  EXPECT_DOUBLE_EQ(rig.first_start_s(), 0.0);
  rig.step(0.01, kDt);
  EXPECT_DOUBLE_EQ(rig.state(PropellerAxis::kHorizontal).request_N, 1.0);
  EXPECT_DOUBLE_EQ(rig.state(PropellerAxis::kVertical).request_N, 0.0);
  rig.step(0.3, kDt);
  EXPECT_DOUBLE_EQ(rig.state(PropellerAxis::kHorizontal).request_N, 3.0);
  EXPECT_DOUBLE_EQ(rig.state(PropellerAxis::kVertical).request_N, 1.5);
}

// --- Schedule shapes ---------------------------------------------------------------------------

TEST(DisturbanceSchedule, PulseEnds) {
  DisturbanceSchedule s;
  s.type = DisturbanceSchedule::Type::kPulse;
  s.start_s = 1.0;
  s.duration_s = 0.5;
  s.magnitude_N = 2.0;
  EXPECT_DOUBLE_EQ(s.request_N(0.99, {}), 0.0);
  EXPECT_DOUBLE_EQ(s.request_N(1.0, {}), 2.0);
  EXPECT_DOUBLE_EQ(s.request_N(1.49, {}), 2.0);
  EXPECT_DOUBLE_EQ(s.request_N(1.5, {}), 0.0);
  EXPECT_DOUBLE_EQ(s.request_N(10.0, {}), 0.0);

  // Through the rig: the thrust decays to ~0 after the pulse.
  const RigSetup p = DefaultWith(
      "[{propeller: horizontal, type: pulse, start_s: 0.05, duration_s: 0.1, magnitude_N: 2.0}]");
  DisturbanceRig rig(p.rig, p.schedules, 1);
  const auto h = StepRig(rig, 1000, PropellerAxis::kHorizontal);  // 0.5 s
  EXPECT_GT(h[299].thrust_N, 1.5);                                // end of the pulse (t = 0.1495)
  EXPECT_EQ(h[301].throttle, 0);
  EXPECT_LT(h.back().thrust_N, 0.01 * 2.0);
}

TEST(DisturbanceSchedule, RampReachesMagnitudeAtEnd) {
  DisturbanceSchedule s;
  s.type = DisturbanceSchedule::Type::kRamp;
  s.start_s = 2.0;
  s.end_s = 4.0;
  s.magnitude_N = 3.0;
  EXPECT_DOUBLE_EQ(s.request_N(1.9, {}), 0.0);
  EXPECT_DOUBLE_EQ(s.request_N(2.0, {}), 0.0);
  EXPECT_DOUBLE_EQ(s.request_N(3.0, {}), 1.5);
  EXPECT_DOUBLE_EQ(s.request_N(3.5, {}), 2.25);
  EXPECT_DOUBLE_EQ(s.request_N(4.0, {}), 3.0);
  EXPECT_DOUBLE_EQ(s.request_N(100.0, {}), 3.0);  // held after the ramp
  for (double t = 2.0; t < 4.0; t += 0.01) {
    EXPECT_LE(s.request_N(t, {}), s.request_N(t + 0.01, {}) + 1e-12);
  }
  // A ramp with end_s = start_s is a step.
  s.end_s = 2.0;
  EXPECT_DOUBLE_EQ(s.request_N(2.0, {}), 3.0);
}

TEST(DisturbanceSchedule, StepHolds) {
  DisturbanceSchedule s;
  s.start_s = 15.0;
  s.magnitude_N = 3.0;
  EXPECT_DOUBLE_EQ(s.request_N(14.9995, {}), 0.0);
  EXPECT_DOUBLE_EQ(s.request_N(15.0, {}), 3.0);
  EXPECT_DOUBLE_EQ(s.request_N(1000.0, {}), 3.0);
}

std::vector<double> RandomRequests(std::uint64_t seed, double magnitude = 2.0) {
  const RigSetup p = DefaultWith(
      "[{propeller: horizontal, type: random, start_s: 0.1, end_s: 1.1, period_s: 0.05, "
      "magnitude_N: " +
      std::to_string(magnitude) + "}]");
  DisturbanceRig rig(p.rig, p.schedules, seed);
  std::vector<double> out;
  for (const auto& s : StepRig(rig, 2400, PropellerAxis::kHorizontal)) out.push_back(s.request_N);
  return out;  // 0 .. 1.2 s
}

TEST(DisturbanceSchedule, RandomLevelsStayWithinMagnitude) {
  const auto r = RandomRequests(11);
  std::set<double> levels;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double t = k * kDt;
    EXPECT_GE(r[k], 0.0) << "t " << t;
    EXPECT_LE(r[k], 2.0) << "t " << t;
    if (t < 0.1 - 1e-9 || t >= 1.1 + 1e-9) {
      EXPECT_DOUBLE_EQ(r[k], 0.0) << "t " << t;
    }
    if (t >= 0.1 + 1e-9 && t < 1.1 - 1e-9) levels.insert(r[k]);
  }
  // A new level every period: 20 periods, (almost surely) 20 different levels.
  EXPECT_GE(levels.size(), 18u);
  EXPECT_LE(levels.size(), 21u);
  // Within one period the level is held.
  const std::size_t k0 = static_cast<std::size_t>(std::lround(0.2 / kDt)) + 1;
  for (std::size_t k = k0; k < k0 + 90; ++k) EXPECT_DOUBLE_EQ(r[k], r[k0]);
  // Spread over the range, not stuck at one end.
  EXPECT_LT(*levels.begin(), 0.7);
  EXPECT_GT(*levels.rbegin(), 1.3);
}

TEST(DisturbanceSchedule, RandomIsDeterministicPerSeed) {
  EXPECT_EQ(RandomRequests(11), RandomRequests(11));
  EXPECT_EQ(RandomRequests(0), RandomRequests(0));
  EXPECT_NE(RandomRequests(11), RandomRequests(12));
  EXPECT_NE(RandomRequests(0), RandomRequests(1));
}

TEST(DisturbanceSchedule, RandomLevelsComeFromTheListPerPeriod) {
  DisturbanceSchedule s;
  s.type = DisturbanceSchedule::Type::kRandom;
  s.start_s = 1.0;
  s.end_s = 1.3;
  s.period_s = 0.1;
  s.magnitude_N = 1.0;
  const std::vector<double> levels = {0.1, 0.2, 0.3};
  EXPECT_DOUBLE_EQ(s.request_N(0.99, levels), 0.0);
  EXPECT_DOUBLE_EQ(s.request_N(1.05, levels), 0.1);
  EXPECT_DOUBLE_EQ(s.request_N(1.15, levels), 0.2);
  EXPECT_DOUBLE_EQ(s.request_N(1.25, levels), 0.3);
  EXPECT_DOUBLE_EQ(s.request_N(1.3, levels), 0.0);
  EXPECT_DOUBLE_EQ(s.request_N(1.05, {}), 0.0);
}

// --- Parsing -----------------------------------------------------------------------------------

TEST(ParseDisturbances, ReadsEveryType) {
  const std::string yaml =
      "sim:\n"
      "  disturbances:\n"
      "    - {propeller: horizontal, type: step, start_s: 1, magnitude_N: -3}\n"
      "    - {propeller: vertical, type: ramp, start_s: 2, end_s: 4, magnitude_N: 1}\n"
      "    - {propeller: horizontal, type: pulse, start_s: 3, duration_s: 0.2, magnitude_N: -2}\n"
      "    - {propeller: vertical, type: random, start_s: 5, end_s: 6, period_s: 0.1,"
      " magnitude_N: 1.5}\n";
  config::Config c = config::Config::from_string(yaml, "test.yaml");
  model::RigDescription rig = DefaultRig();
  rig.propellers[0].direction = -1.0;  // the -3 N step pushes -x
  const std::vector<DisturbanceSchedule> schedules =
      parse_disturbance_schedules(c.section("sim"), rig);
  EXPECT_NO_THROW(c.check_all_used());
  ASSERT_EQ(schedules.size(), 4u);
  using T = DisturbanceSchedule::Type;
  EXPECT_EQ(schedules[0].type, T::kStep);
  EXPECT_EQ(schedules[0].axis, PropellerAxis::kHorizontal);
  EXPECT_DOUBLE_EQ(schedules[0].magnitude_N, -3.0);
  EXPECT_EQ(schedules[1].type, T::kRamp);
  EXPECT_EQ(schedules[1].axis, PropellerAxis::kVertical);
  EXPECT_DOUBLE_EQ(schedules[1].end_s, 4.0);
  EXPECT_EQ(schedules[2].type, T::kPulse);
  EXPECT_DOUBLE_EQ(schedules[2].duration_s, 0.2);
  EXPECT_EQ(schedules[3].type, T::kRandom);
  EXPECT_DOUBLE_EQ(schedules[3].period_s, 0.1);
  EXPECT_DOUBLE_EQ(schedules[3].end_s, 6.0);
  EXPECT_DOUBLE_EQ(schedules[3].start_s, 5.0);
}

TEST(ParseDisturbances, ValidScheduleParses) {
  EXPECT_EQ(ParseError(SimYaml("propeller: horizontal, type: step, start_s: 15, magnitude_N: 3")),
            "");
  EXPECT_EQ(ParseError(SimYaml("")), "");
}

TEST(ParseDisturbances, UnknownTypeNamesTheKey) {
  const std::string e =
      ParseError(SimYaml("propeller: horizontal, type: sine, start_s: 1, magnitude_N: 3"));
  EXPECT_THAT(e, HasSubstr("sim.disturbances.0.type"));
  EXPECT_THAT(e, HasSubstr("sine"));
  EXPECT_THAT(e, HasSubstr("step, ramp, pulse, random"));
}

TEST(ParseDisturbances, UnknownPropellerNamesTheKey) {
  EXPECT_THAT(ParseError(SimYaml("propeller: lateral, type: step, start_s: 1, magnitude_N: 3")),
              HasSubstr("sim.disturbances.0.propeller"));
}

TEST(ParseDisturbances, MissingKeyOfTheTypeNamesIt) {
  EXPECT_THAT(ParseError(SimYaml("propeller: horizontal, type: ramp, start_s: 1, magnitude_N: 3")),
              HasSubstr("sim.disturbances.0.end_s"));
  EXPECT_THAT(ParseError(SimYaml("propeller: horizontal, type: pulse, start_s: 1, magnitude_N: 3")),
              HasSubstr("sim.disturbances.0.duration_s"));
  EXPECT_THAT(ParseError(SimYaml(
                  "propeller: horizontal, type: random, start_s: 1, end_s: 2, magnitude_N: 3")),
              HasSubstr("sim.disturbances.0.period_s"));
  EXPECT_THAT(ParseError(SimYaml("propeller: horizontal, type: step, start_s: 1")),
              HasSubstr("sim.disturbances.0.magnitude_N"));
  EXPECT_THAT(ParseError(SimYaml("propeller: horizontal, type: step, magnitude_N: 1")),
              HasSubstr("sim.disturbances.0.start_s"));
}

TEST(ParseDisturbances, KeyOfAnotherTypeNamesIt) {
  EXPECT_THAT(ParseError(SimYaml(
                  "propeller: horizontal, type: step, start_s: 1, end_s: 3, magnitude_N: 3")),
              HasSubstr("sim.disturbances.0.end_s"));
  EXPECT_THAT(ParseError(SimYaml("propeller: horizontal, type: ramp, start_s: 1, end_s: 3, "
                                 "duration_s: 1, magnitude_N: 3")),
              HasSubstr("sim.disturbances.0.duration_s"));
  EXPECT_THAT(ParseError(SimYaml("propeller: horizontal, type: pulse, start_s: 1, "
                                 "duration_s: 1, period_s: 0.1, magnitude_N: 3")),
              HasSubstr("sim.disturbances.0.period_s"));
}

TEST(ParseDisturbances, RampEndBeforeStartIsRejected) {
  EXPECT_THAT(ParseError(SimYaml(
                  "propeller: horizontal, type: ramp, start_s: 5, end_s: 3, magnitude_N: 3")),
              HasSubstr("sim.disturbances.0.end_s"));
}

// The rig left `sim` for the top-level `rig`: a tree that still has it is told where it went.
TEST(ParseDisturbances, PropellersInSimSayWhereTheyMoved) {
  config::Config c = config::Config::from_string(
      "sim:\n  include: " + kSimDefault.string() +
          "\n  propellers:\n    horizontal: {direction: 1, time_constant_s: 0.05}\n",
      "old_scenario.yaml");
  try {
    (void)parse_sim_params(c.section("sim"), DefaultRig(), 1e-3, 9.81);
    FAIL() << "no ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("old_scenario.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("sim.propellers"));
    EXPECT_THAT(e.what(), HasSubstr("config/rig/default.yaml"));
  }
}

// --- What the rig can push ----------------------------------------------------------------------

/// A `sim:` tree with several schedules, each a YAML flow map body.
std::string SimYamlList(const std::vector<std::string>& schedules) {
  std::string y = "sim:\n  disturbances:\n";
  for (const auto& s : schedules) y += "    - {" + s + "}\n";
  return y;
}

TEST(RigLimits, BeyondTheThrustCurveNamesTheRigsLimit) {
  EXPECT_EQ(ParseError(SimYaml("propeller: horizontal, type: step, start_s: 1, magnitude_N: 40")),
            "test.yaml: sim.disturbances.0.magnitude_N: 40 N is beyond the horizontal "
            "propeller's thrust (12.47 N at full throttle, rig.thrust_curve)");
  // Every shape: a ramp's end level, a pulse's level, a random schedule's maximum.
  EXPECT_EQ(
      ParseError(SimYaml("propeller: vertical, type: ramp, start_s: 1, end_s: 2, magnitude_N: 13")),
      "test.yaml: sim.disturbances.0.magnitude_N: 13 N is beyond the vertical propeller's "
      "thrust (12.47 N at full throttle, rig.thrust_curve)");
  EXPECT_THAT(ParseError(SimYaml("propeller: horizontal, type: pulse, start_s: 0.5, "
                                 "duration_s: 0.2, magnitude_N: 20")),
              HasSubstr("sim.disturbances.0.magnitude_N: 20 N is beyond"));
  EXPECT_THAT(ParseError(SimYaml("propeller: horizontal, type: random, start_s: 1, end_s: 2, "
                                 "period_s: 0.1, magnitude_N: 12.5")),
              HasSubstr("sim.disturbances.0.magnitude_N: 12.5 N is beyond"));
}

// A request is sent as a whole DShot value: the top of the curve as the message prints it
// (12.47 N for 12.4693 N) is within half a count (3 mN) and reachable; 12.48 N is not.
TEST(RigLimits, TheTopAsPrintedIsReachable) {
  EXPECT_EQ(
      ParseError(SimYaml("propeller: horizontal, type: step, start_s: 1, magnitude_N: 12.47")), "");
  EXPECT_THAT(
      ParseError(SimYaml("propeller: horizontal, type: step, start_s: 1, magnitude_N: 12.48")),
      HasSubstr("12.48 N is beyond"));
  const model::RigDescription rig = DefaultRig();
  const double per_count = rig.thrust_curve.max_thrust_N() / (2047 - 48);
  EXPECT_NEAR(rig.thrust_curve.reachable_N(), rig.thrust_curve.max_thrust_N() + per_count / 2,
              1e-12);
  // What the rig sends for the largest reachable request: full throttle, not beyond.
  DisturbanceRig at_top(rig, {Step(PropellerAxis::kHorizontal, rig.thrust_curve.reachable_N())}, 1);
  at_top.step(0.0, kDt);
  EXPECT_EQ(at_top.state(PropellerAxis::kHorizontal).throttle, model::kDshotThrottleMax);
}

TEST(RigLimits, AgainstTheMountingSaysHowToMountIt) {
  EXPECT_EQ(ParseError(SimYaml("propeller: horizontal, type: step, start_s: 1, magnitude_N: -3")),
            "test.yaml: sim.disturbances.0.magnitude_N: -3 N pushes against the horizontal "
            "propeller's mounting (rig.horizontal.direction 1 thrusts +x only); mount it the "
            "other way round (rig.horizontal.direction: -1) to push -x");
  model::RigDescription down = DefaultRig();
  down.propellers[1].direction = -1.0;
  EXPECT_EQ(ParseError(SimYaml("propeller: vertical, type: pulse, start_s: 1, duration_s: 0.1, "
                               "magnitude_N: 2"),
                       down),
            "test.yaml: sim.disturbances.0.magnitude_N: 2 N pushes against the vertical "
            "propeller's mounting (rig.vertical.direction -1 thrusts -z only); mount it the other "
            "way round (rig.vertical.direction: 1) to push +z");
  EXPECT_EQ(
      ParseError(SimYaml("propeller: vertical, type: step, start_s: 1, magnitude_N: -2"), down),
      "");
  EXPECT_THAT(
      ParseError(SimYaml("propeller: vertical, type: step, start_s: 1, magnitude_N: -13"), down),
      HasSubstr("-13 N is beyond the vertical propeller's thrust"));
  // No push at all pushes against nothing.
  EXPECT_EQ(ParseError(SimYaml("propeller: horizontal, type: step, start_s: 1, magnitude_N: 0")),
            "");
}

// A curve measured below full throttle: the rig's top is where it ends.
TEST(RigLimits, ACurveEndingBelowFullThrottleNamesItsTop) {
  model::RigDescription rig = DefaultRig();
  rig.thrust_curve = {{48.0, 1500.0}, {0.0, 8.0}};
  EXPECT_EQ(
      ParseError(SimYaml("propeller: horizontal, type: step, start_s: 1, magnitude_N: 9"), rig),
      "test.yaml: sim.disturbances.0.magnitude_N: 9 N is beyond the horizontal propeller's "
      "thrust (8 N at throttle 1500, the top of rig.thrust_curve)");
}

TEST(RigLimits, OverlappingSchedulesOnOnePropellerMustFitTogether) {
  // 8 N held from 1 s and a 6 N pulse at 2 s: 14 N while both push.
  EXPECT_EQ(
      ParseError(SimYamlList({"propeller: horizontal, type: step, start_s: 1, magnitude_N: 8",
                              "propeller: vertical, type: step, start_s: 0, magnitude_N: 12",
                              "propeller: horizontal, type: pulse, start_s: 2, duration_s: 0.5, "
                              "magnitude_N: 6"})),
      "test.yaml: sim.disturbances: schedules 0 + 2 on the horizontal propeller add up to "
      "14 N at t = 2 s, beyond its thrust (12.47 N at full throttle, rig.thrust_curve)");
  // The same pulse after the step has ended (a pulse too), and on the other propeller: fine.
  EXPECT_EQ(ParseError(SimYamlList(
                {"propeller: horizontal, type: pulse, start_s: 1, duration_s: 1, magnitude_N: 8",
                 "propeller: horizontal, type: pulse, start_s: 2, duration_s: 0.5, "
                 "magnitude_N: 6",
                 "propeller: vertical, type: step, start_s: 0, magnitude_N: 6"})),
            "");
  // A ramp reaching 10 N at 5 s under a 3 N pulse ending then: 12 N when the pulse starts,
  // 13 N just before 5 s, 10 N from 5 s.
  EXPECT_EQ(ParseError(SimYamlList(
                {"propeller: vertical, type: ramp, start_s: 0, end_s: 5, magnitude_N: 10",
                 "propeller: vertical, type: pulse, start_s: 4.5, duration_s: 0.5, "
                 "magnitude_N: 3"})),
            "test.yaml: sim.disturbances: schedules 0 + 1 on the vertical propeller add up to "
            "13 N just before t = 5 s, beyond its thrust (12.47 N at full throttle, "
            "rig.thrust_curve)");
  // Below the limit together: fine.
  EXPECT_EQ(ParseError(SimYamlList(
                {"propeller: vertical, type: ramp, start_s: 0, end_s: 5, magnitude_N: 10",
                 "propeller: vertical, type: pulse, start_s: 4.5, duration_s: 0.5, "
                 "magnitude_N: 2"})),
            "");
}

// A random schedule's levels may reach its magnitude in any period: it counts at its maximum.
TEST(RigLimits, RandomCountsAtItsMaximumInASum) {
  EXPECT_EQ(ParseError(SimYamlList(
                {"propeller: horizontal, type: random, start_s: 1, end_s: 3, period_s: 0.1, "
                 "magnitude_N: 10",
                 "propeller: horizontal, type: step, start_s: 2, magnitude_N: 3"})),
            "test.yaml: sim.disturbances: schedules 0 + 1 on the horizontal propeller add up to "
            "as much as 13 N at t = 2 s (a random schedule at its maximum), beyond its thrust "
            "(12.47 N at full throttle, rig.thrust_curve)");
  // After its end_s the random schedule asks nothing.
  EXPECT_EQ(ParseError(SimYamlList(
                {"propeller: horizontal, type: random, start_s: 1, end_s: 3, period_s: 0.1, "
                 "magnitude_N: 10",
                 "propeller: horizontal, type: step, start_s: 3, magnitude_N: 3"})),
            "");
}

// A push written with --set, the whole list as a YAML flow sequence: read and checked like a
// file's, its errors naming --set.
TEST(RigLimits, ListSetOnTheCommandLineIsCheckedAndNamed) {
  auto parse = [&](const std::string& list) {
    config::Config c = config::Config::from_string(SimYaml(""), "test.yaml");
    c.set("sim.disturbances", list);
    std::vector<DisturbanceSchedule> out =
        parse_disturbance_schedules(c.section("sim"), DefaultRig());
    c.check_all_used();
    return out;
  };
  const auto ok = parse(
      "[{propeller: horizontal, type: pulse, start_s: 0.5, magnitude_N: 3, duration_s: 0.2}]");
  ASSERT_EQ(ok.size(), 1u);
  EXPECT_EQ(ok[0].type, DisturbanceSchedule::Type::kPulse);
  EXPECT_DOUBLE_EQ(ok[0].duration_s, 0.2);
  auto error = [&](const std::string& list) {
    try {
      parse(list);
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(
      error("[{propeller: horizontal, type: step, start_s: 0.5, magnitude_N: 40}]"),
      "--set: sim.disturbances.0.magnitude_N: 40 N is beyond the horizontal propeller's thrust "
      "(12.47 N at full throttle, rig.thrust_curve)");
  EXPECT_EQ(error("[{propeller: horizontal, type: step, start_s: 0.5, magnitude_N: 3, "
                  "duration_s: 1}]"),
            "--set: sim.disturbances.0.duration_s: unknown key");
}

}  // namespace
}  // namespace stride::sim
