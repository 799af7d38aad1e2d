// The touchdown rules shared by the walking controllers: a switch closure counts only low, late
// enough and after the switch opened in the step; a foot held above its descending target after
// the planned end is down; the timeout ends the step anyway.
#include "control/touchdown.hpp"

#include <gtest/gtest.h>

namespace stride::control {
namespace {

constexpr double kT = 0.3;  // nominal step
constexpr double kDt = 0.001;

struct Foot {
  bool closed = false;
  double z_m = 0.0;
  double target_m = 0.0;
};

// Runs one step of kDt ticks from t = 0; foot(t) says what the sensors show. Returns the cause
// and the time of the first touchdown (cause kNone and t past 3 T if none).
std::pair<TouchdownCause, double> RunStep(const TouchdownParams& p, double t_end,
                                          Foot (*foot)(double)) {
  TouchdownDetector d;
  d.begin_step();
  for (int i = 0; i <= static_cast<int>(3.0 * kT / kDt); ++i) {
    const double t = i * kDt;
    const Foot f = foot(t);
    const TouchdownCause c = d.update(p, t, kT, t_end, f.closed, f.z_m, f.target_m);
    if (c != TouchdownCause::kNone) return {c, t};
  }
  return {TouchdownCause::kNone, 1e9};
}

// A swing that lifts (switch open from 5 ms), descends to the ground at 0.28 s and closes there.
Foot NormalSwing(double t) { return {t < 0.005 || t >= 0.28, t >= 0.28 ? 0.0 : 0.02, 0.0}; }

TEST(Touchdown, SwitchClosureOnTheGroundAfterTheMinPhaseEndsTheStep) {
  const auto [cause, t] = RunStep(TouchdownParams{}, kT, NormalSwing);
  EXPECT_EQ(cause, TouchdownCause::kSwitch);
  EXPECT_NEAR(t, 0.28, 1.01 * kDt);
}

TEST(Touchdown, ClosureBeforeTheMinPhaseIsIgnored) {
  // Closed (a scuff) at 0.1 s, low, then open again until 0.2 s.
  const auto [cause, t] = RunStep(TouchdownParams{}, kT, [](double t) {
    return Foot{t < 0.005 || (t > 0.1 && t < 0.12) || t >= 0.2, 0.0, 0.0};
  });
  EXPECT_EQ(cause, TouchdownCause::kSwitch);
  EXPECT_NEAR(t, 0.2, 1.01 * kDt);
}

TEST(Touchdown, ClosureWithTheFootInTheAirIsIgnored) {
  // The switch closes at mid-swing (stuck closed, chatter) with the foot 4 cm up; it lands at
  // 0.3 s, still closed: that is the touchdown, not mid-swing.
  const auto [cause, t] = RunStep(TouchdownParams{}, kT, [](double t) {
    return Foot{t < 0.005 || t >= 0.16, t < 0.3 ? 0.04 : 0.0, 0.0};
  });
  EXPECT_EQ(cause, TouchdownCause::kSwitch);
  EXPECT_NEAR(t, 0.3, 1.01 * kDt);
}

TEST(Touchdown, SwitchNeverOpenedInTheStepIsNoTouchdown) {
  // Stuck closed from lift-off; the foot follows its target into a hole (never blocked): only
  // the timeout ends the step.
  TouchdownParams p;
  const auto [cause, t] = RunStep(p, kT, [](double t) {
    const double z = t < kT ? 0.02 : -0.2 * (t - kT);
    return Foot{true, z, z};
  });
  EXPECT_EQ(cause, TouchdownCause::kTimeout);
  EXPECT_NEAR(t, p.timeout_phase * kT, 1.01 * kDt);
}

TEST(Touchdown, FootHeldAboveItsDescendingTargetIsDownWithoutTheSwitch) {
  // Switch stuck open; the foot reaches the ground at the planned end and stays there while the
  // target keeps descending at 0.2 m/s: down once it is blocked_margin_m above the target.
  TouchdownParams p;
  const auto [cause, t] = RunStep(p, kT, [](double t) {
    return Foot{false, t < kT ? 0.01 : 0.0, t < kT ? 0.01 : -0.2 * (t - kT)};
  });
  EXPECT_EQ(cause, TouchdownCause::kBlocked);
  EXPECT_NEAR(t, kT + p.blocked_margin_m / 0.2, 2.0 * kDt);
}

TEST(Touchdown, BlockedFootCountsOnlyAfterThePlannedEnd) {
  // 2 cm above its target all the swing long (tracking lag): not a touchdown before t_end.
  TouchdownParams p;
  const double t_end = 0.25;  // a step the step-time adaptation shortened
  const auto [cause, t] = RunStep(p, t_end, [](double) { return Foot{false, 0.03, 0.01}; });
  EXPECT_EQ(cause, TouchdownCause::kBlocked);
  EXPECT_NEAR(t, t_end, 1.01 * kDt);
}

TEST(Touchdown, ZeroMarginTurnsTheBlockedRuleOffAndTheTimeoutFollowsThePlannedEnd) {
  TouchdownParams p;
  p.blocked_margin_m = 0.0;
  const double t_end = 0.25;
  const auto [cause, t] = RunStep(p, t_end, [](double) { return Foot{false, 0.05, 0.0}; });
  EXPECT_EQ(cause, TouchdownCause::kTimeout);
  EXPECT_NEAR(t, p.timeout_phase * t_end, 1.01 * kDt);
}

TEST(Touchdown, CountsTouchdownsByCause) {
  TouchdownDetector d;
  const TouchdownParams p;
  d.begin_step();
  EXPECT_EQ(d.update(p, 0.01, kT, kT, false, 0.02, 0.02), TouchdownCause::kNone);
  EXPECT_EQ(d.update(p, 0.2, kT, kT, true, 0.0, 0.0), TouchdownCause::kSwitch);
  d.begin_step();
  EXPECT_EQ(d.update(p, 0.31, kT, kT, false, 0.0, -0.02), TouchdownCause::kBlocked);
  EXPECT_EQ(d.count(TouchdownCause::kSwitch), 1);
  EXPECT_EQ(d.count(TouchdownCause::kBlocked), 1);
  EXPECT_EQ(d.count(TouchdownCause::kTimeout), 0);
  EXPECT_EQ(d.count(TouchdownCause::kNone), 0);
}

}  // namespace
}  // namespace stride::control
