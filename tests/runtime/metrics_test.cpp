// The metrics against series worked out by hand: synthetic CycleRecords with a known boom
// trajectory, steps, electrical and mechanical power, COM and foot velocities and a push, and the
// numbers summary.json must report for them, computed in the comments from the definitions in
// docs/metrics.md. Then the outcome of a run (walked, fell, fault, interrupted) and what a
// back-end that measures less (the hardware) gets: null, or an estimate named `_estimated`.
//
// The series run at 100 Hz (control_period_s = 0.01), the metrics' trace rate, so every cycle is
// a trace sample and the last half starts exactly at duration_s / 2.
#include "runtime/metrics.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "runtime/run_folder.hpp"

namespace stride::runtime {
namespace {

using ::testing::HasSubstr;

constexpr double kDt = 0.01;       // one cycle
constexpr double kMass = 2.0;      // kg
constexpr double kGravity = 10.0;  // m/s^2: weight 20 N
constexpr double kTol = 1e-12;

MetricsSetup Setup() {
  MetricsSetup m;
  m.total_mass_kg = kMass;
  m.voltage_limit_V = 12.0;
  m.control_period_s = kDt;
  m.gravity_mps2 = kGravity;
  // k_t N / R = 0.5 N m/V, (k_t N)(k_e N)/R = 0.5 N m s/rad, k_t N = 1 N m/A.
  m.motor.resistance_ohm = 2.0;
  m.motor.torque_constant_Nm_per_A = 0.01;
  m.motor.back_emf_constant_Vs_per_rad = 0.01;
  m.motor.gear_ratio = 100.0;
  m.motor.voltage_limit_V = 12.0;
  return m;
}

/// The scenario summary_json names (only its name and seed are read).
const Scenario& HandWorked() {
  static const Scenario scenario = [] {
    Scenario s;
    s.name = "hand_worked";
    return s;
  }();
  return scenario;
}

double Time(int k) { return k / 100.0; }  // correctly rounded: Time(100) == 1.0 exactly

// --- The walk: 200 cycles (t = 0 .. 1.99 s, duration 2.0 s), walking throughout
// -------------------
//
// Touchdowns every 0.2 s (t = 0.2, 0.4, ..., 1.8: 9 steps). Between them the boom moves at
// 0.1 m/s and 0.3 m/s in turn (0.1 on [0, 0.2], 0.3 on [0.2, 0.4], ...), so
//   x(0.2 i) = 0.02, 0.08, 0.10, 0.16, 0.18, 0.24, 0.26, 0.32, 0.34 (i = 1..9), x(1.0) = 0.18,
//   x(1.99) = 0.34 + 0.3 * 0.19 = 0.397.
// Each step's realised length is what the boom moved during it: 0.02 (slow) or 0.06 (fast).
// v_des = 0.15 m/s.
constexpr double kVDes = 0.15;

double BoomX(double t) {
  double x = 0.0;
  for (int i = 0; i < 10; ++i) {
    const double t0 = 0.2 * i, t1 = std::min(t, 0.2 * (i + 1));
    if (t1 <= t0) break;
    x += (i % 2 == 0 ? 0.1 : 0.3) * (t1 - t0);
  }
  return x;
}

CycleRecord WalkCycle(int k) {
  CycleRecord r;
  r.obs.time_s = Time(k);
  r.state.walk_state = WalkState::kWalking;
  r.state.velocity_desired_mps = kVDes;
  r.state.stance = Side::kRight;
  r.state.steps = k / 20;           // +1 at k = 20, 40, ..., 180
  const int i = r.state.steps - 1;  // the segment the last step covered
  r.state.last_step_length_m = i < 0 ? 0.0 : (i % 2 == 0 ? 0.02 : 0.06);
  r.has_diag = true;
  Diagnostics& d = r.diag;
  d.base_x_m = BoomX(r.obs.time_s);
  // Electrical: joint 0 draws V I = 6 V * 0.5 A = 3 W (10 W in the first half: 6 V * 5/3 A);
  // joint 1 feeds power back (6 V * -1 A), which is not energy drawn.
  d.voltage_V = {6.0, 6.0, 0.0, 0.0};
  d.current_A = {k < 100 ? 10.0 / 6.0 : 0.5, -1.0, 0.0, 0.0};
  // Mechanical: joint 2 does 2 N m * 1 rad/s = 2 W of positive work; joint 3 absorbs.
  d.torque_Nm = {0.0, 0.0, 2.0, -1.5};
  d.qd_radps = {0.0, 0.0, 1.0, 1.0};
  // COM 0.1 m/s on even cycles, 0.3 on odd; stance (right) foot slips 0.03 / 0.04 m/s; the left
  // foot's value must not count.
  d.com_xd_mps = k % 2 == 0 ? 0.1 : 0.3;
  d.foot_xd_mps = {k % 2 == 0 ? 0.03 : 0.04, 9.0};
  return r;
}

Summary RunSeries(int cycles, const std::function<CycleRecord(int)>& cycle,
                  const LoopResult& loop = {}, const MetricsSetup& setup = Setup()) {
  MetricsAccumulator m(setup);
  m.begin({});
  for (int k = 0; k < cycles; ++k) m.write(cycle(k));
  return m.finish(cycles * kDt, 1.0, loop);
}

TEST(MetricsByHand, TheLastHalfIsOneWindowForSpeedStepsEnergyAndVelocities) {
  const Summary s = RunSeries(200, WalkCycle);
  // Window: the sample at t = 1.0 s to the last cycle, t = 1.99 s; the cycles after its start
  // (k = 101..199, 99 cycles, 0.99 s) count.
  EXPECT_DOUBLE_EQ(s.last_half_start_s, 1.0);
  EXPECT_DOUBLE_EQ(s.last_half_end_s, 1.99);
  // Speed: (0.397 - 0.18) / 0.99; its error |0.217 / 0.99 - 0.15|.
  EXPECT_NEAR(s.mean_velocity_mps, 0.217 / 0.99, kTol);
  EXPECT_NEAR(s.velocity_error_mps, 0.217 / 0.99 - 0.15, kTol);
  // Steps landing in (1.0, 1.99]: 1.2 (fast), 1.4 (slow), 1.6 (fast), 1.8 (slow); their speeds
  // 0.3, 0.1, 0.3, 0.1 -> |v - 0.15| = 0.15, 0.05, 0.15, 0.05, mean 0.1; lengths mean 0.04.
  EXPECT_NEAR(s.step_velocity_error_mps, 0.1, kTol);
  EXPECT_NEAR(s.step_length_mean_m, 0.04, kTol);
  EXPECT_EQ(s.steps, 9);
  // Energy: 99 cycles * 3 W * 0.01 s = 2.97 J (the 10 W of the first half do not count, the
  // regenerating joint neither), over 0.217 m; power 2.97 / 0.99 = 3 W.
  EXPECT_EQ(s.electrical, Provenance::kMeasured);
  EXPECT_NEAR(s.energy_window_J, 2.97, kTol);
  EXPECT_NEAR(s.distance_window_m, 0.217, kTol);
  EXPECT_NEAR(s.power_mean_W, 3.0, kTol);
  // COT = 2.97 / (2 kg * 10 m/s^2 * 0.217 m); mechanical: 99 * 2 W * 0.01 s = 1.98 J.
  EXPECT_NEAR(s.cot, 2.97 / (20.0 * 0.217), kTol);
  EXPECT_NEAR(s.cot_mechanical, 1.98 / (20.0 * 0.217), kTol);
  // The costs are energy over weight times distance: the same window.
  EXPECT_NEAR(s.cot, s.energy_window_J / (kMass * kGravity * s.distance_window_m), kTol);
  // COM: odd k = 101..199 (50 cycles at 0.3), even k = 102..198 (49 at 0.1).
  const double mean = (50 * 0.3 + 49 * 0.1) / 99.0;
  const double mean_sq = (50 * 0.09 + 49 * 0.01) / 99.0;
  EXPECT_NEAR(s.com_velocity_mean_mps, mean, kTol);
  EXPECT_NEAR(s.com_velocity_std_mps, std::sqrt(mean_sq - mean * mean), 1e-9);
  // Slip: 49 cycles at 0.03, 50 at 0.04, walking throughout.
  EXPECT_NEAR(s.stance_slip_rms_mps, std::sqrt((49 * 0.0009 + 50 * 0.0016) / 99.0), kTol);
  // The whole run: peak |torque| 2 N m; no |V| at the 12 V limit.
  EXPECT_DOUBLE_EQ(s.peak_torque_Nm, 2.0);
  EXPECT_DOUBLE_EQ(s.voltage_saturation_fraction, 0.0);
  EXPECT_FALSE(s.has_push);
  EXPECT_EQ(s.outcome, Outcome::kWalked);
  EXPECT_FALSE(s.fell);
  EXPECT_EQ(s.outcome_reason, "ran its 2.0 s; final state walking");
}

TEST(MetricsByHand, TheMeanSpeedErrorAndThePerStepErrorAreDifferentNumbers) {
  // With v_des = 0.2 instead the steps' speeds 0.3 / 0.1 average to it: the mean speed error is
  // small, every step is 0.1 m/s off.
  const Summary s = RunSeries(200, [](int k) {
    CycleRecord r = WalkCycle(k);
    r.state.velocity_desired_mps = 0.2;
    return r;
  });
  EXPECT_NEAR(s.velocity_error_mps, 0.217 / 0.99 - 0.2, kTol);  // 0.0192
  EXPECT_NEAR(s.step_velocity_error_mps, 0.1, kTol);
}

// --- A push: 1000 cycles (10 s); 0.2 m/s until t = 5 s, then 0.4 m/s; steps every 0.5 s; the
// push scheduled at 6 s; v_des 0.2 m/s.
CycleRecord PushCycle(int k) {
  CycleRecord r;
  const double t = Time(k);
  r.obs.time_s = t;
  r.state.walk_state = WalkState::kWalking;
  r.state.velocity_desired_mps = 0.2;
  r.state.steps = k / 50;  // touchdowns at 0.5, 1.0, ..., 9.5
  r.state.last_step_length_m = t <= 5.0 + 1e-9 ? 0.1 : 0.2;
  r.has_diag = true;
  r.diag.base_x_m = t <= 5.0 ? 0.2 * t : 1.0 + 0.4 * (t - 5.0);
  r.diag.push_start_s = 6.0;
  return r;
}

TEST(MetricsByHand, PushErrorsAreMeansOverTheStepsOfTheirWindows) {
  const Summary s = RunSeries(1000, PushCycle);
  ASSERT_TRUE(s.has_push);
  EXPECT_DOUBLE_EQ(s.push_start_s, 6.0);
  // Before: steps landing in [3, 6): 3.0, 3.5, 4.0, 4.5, 5.0 at 0.2 m/s (error 0) and 5.5 at
  // 0.4 m/s (error 0.2): 0.2 / 6.
  EXPECT_NEAR(s.push_step_velocity_error_before_mps, 0.2 / 6.0, kTol);
  // After: steps landing in the last 5 s, [5, 9.99]: 5.0 at 0.2 m/s (error 0, length 0.1 m),
  // then 5.5 .. 9.5, nine at 0.4 m/s (error 0.2, length 0.2 m): 1.8 / 10 and 1.9 / 10.
  EXPECT_NEAR(s.push_step_velocity_error_after_mps, 0.18, kTol);
  EXPECT_NEAR(s.push_step_length_mean_after_m, 0.19, kTol);
  // The last half starts at the 5.0 s sample; the steps after it, 5.5 .. 9.5, are all at
  // 0.4 m/s, and so is the boom.
  EXPECT_NEAR(s.mean_velocity_mps, 0.4, kTol);
  EXPECT_NEAR(s.step_velocity_error_mps, 0.2, kTol);
  const nlohmann::json j = nlohmann::json::parse(summary_json(HandWorked(), s));
  ASSERT_TRUE(j.contains("push"));
  EXPECT_NEAR(j["push"]["step_velocity_error_before_mps"].get<double>(), 0.2 / 6.0, kTol);
  EXPECT_NEAR(j["push"]["step_velocity_error_after_mps"].get<double>(), 0.18, kTol);
  EXPECT_FALSE(j["push"].contains("velocity_error_after_mps")) << "renamed for what it is";
  EXPECT_EQ(j["windows"]["push_after"], "steps landing in the last 5 s of the run");
}

TEST(MetricsByHand, SummaryJsonNamesEachValueAndItsWindow) {
  const Summary s = RunSeries(200, WalkCycle);
  const nlohmann::json j = nlohmann::json::parse(summary_json(HandWorked(), s));
  EXPECT_EQ(j["outcome"], "walked");
  EXPECT_EQ(j["outcome_reason"], "ran its 2.0 s; final state walking");
  EXPECT_FALSE(j["fell"].get<bool>());
  for (const char* family : {"speed", "energy", "com_velocity"}) {
    EXPECT_EQ(j["windows"][family], "last half of the run") << family;
  }
  EXPECT_EQ(j["windows"]["slip"], "walking cycles in the last half of the run");
  EXPECT_EQ(j["windows"]["tracking"], "walking cycles of the whole run");
  EXPECT_EQ(j["windows"]["actuation"], "the whole run");
  EXPECT_EQ(j["windows"]["last_half_s"], nlohmann::json::array({1.0, 1.99}));
  EXPECT_NEAR(j["energy_window_J"].get<double>(), 2.97, kTol);
  EXPECT_NEAR(j["distance_window_m"].get<double>(), 0.217, kTol);
  EXPECT_NEAR(j["step_velocity_error_mps"].get<double>(), 0.1, kTol);
  // The old whole-run keys are gone (their window changed), and nothing is "estimated" here.
  for (const char* gone :
       {"energy_J", "distance_m", "energy_window_J_estimated", "cot_estimated"}) {
    EXPECT_FALSE(j.contains(gone)) << gone;
  }
}

// --- What a back-end measures ----------------------------------------------------------------

// The hardware's declaration: boom, pitch, joints and voltages; no current, torque, COM, feet,
// push or collapse.
CycleRecord HardwareCycle(int k) {
  CycleRecord r = WalkCycle(k);
  DiagnosticFields& f = r.diag.fields;
  f.base_z = f.com = f.current = f.torque = f.feet = f.push = f.servo_flags = f.collapsed =
      DiagnosticSource::kAbsent;
  // 6 V at 2 rad/s on joint 0: tau = 0.5 * 6 - 0.5 * 2 = 2 N m, I = tau / (k_t N) = 2 A, so
  // V I = 12 W and tau w = 4 W. The other joints stand still at 0 V. The fields the back-end
  // does not fill hold garbage that must not show.
  r.diag.voltage_V = {6.0, 0.0, 0.0, 0.0};
  r.diag.qd_radps = {2.0, 0.0, 0.0, 0.0};
  r.diag.current_A = {100.0, 100.0, 100.0, 100.0};
  r.diag.torque_Nm = {50.0, 50.0, 50.0, 50.0};
  r.diag.push_start_s = 0.5;
  r.diag.collapsed = true;
  return r;
}

TEST(MetricsByHand, WhatTheBackEndDoesNotMeasureIsNullOrANamedEstimate) {
  const Summary s = RunSeries(200, HardwareCycle);
  EXPECT_EQ(s.electrical, Provenance::kEstimated);
  EXPECT_EQ(s.mechanical, Provenance::kEstimated);
  // 99 cycles * 12 W * 0.01 s = 11.88 J over 0.217 m; 99 * 4 W * 0.01 s = 3.96 J.
  EXPECT_NEAR(s.energy_window_J, 11.88, 1e-9);
  EXPECT_NEAR(s.power_mean_W, 12.0, 1e-9);
  EXPECT_NEAR(s.cot, 11.88 / (20.0 * 0.217), 1e-9);
  EXPECT_NEAR(s.cot_mechanical, 3.96 / (20.0 * 0.217), 1e-9);
  EXPECT_NEAR(s.peak_torque_Nm, 2.0, 1e-9);
  EXPECT_TRUE(std::isnan(s.com_velocity_mean_mps));
  EXPECT_TRUE(std::isnan(s.stance_slip_rms_mps));
  EXPECT_FALSE(s.has_push) << "the hardware schedules no push";
  EXPECT_EQ(s.outcome, Outcome::kWalked) << "no ground truth of a collapse";
  EXPECT_NEAR(s.mean_velocity_mps, 0.217 / 0.99, kTol) << "the boom is measured";

  const nlohmann::json j = nlohmann::json::parse(summary_json(HandWorked(), s));
  for (const char* key :
       {"energy_window_J", "power_mean_W", "cot", "cot_mechanical", "peak_torque_Nm",
        "com_velocity_mean_mps", "com_velocity_std_mps", "stance_slip_rms_mps"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_TRUE(j[key].is_null()) << key << " = " << j[key];
  }
  EXPECT_NEAR(j["energy_window_J_estimated"].get<double>(), 11.88, 1e-9);
  EXPECT_NEAR(j["power_mean_W_estimated"].get<double>(), 12.0, 1e-9);
  EXPECT_NEAR(j["cot_estimated"].get<double>(), 11.88 / (20.0 * 0.217), 1e-9);
  EXPECT_NEAR(j["cot_mechanical_estimated"].get<double>(), 3.96 / (20.0 * 0.217), 1e-9);
  EXPECT_NEAR(j["peak_torque_Nm_estimated"].get<double>(), 2.0, 1e-9);
  EXPECT_FALSE(j.contains("com_velocity_mean_mps_estimated"));
  EXPECT_NEAR(j["distance_window_m"].get<double>(), 0.217, kTol);
}

TEST(MetricsByHand, WithoutVoltagesNothingElectricalIsEstimated) {
  const Summary s = RunSeries(200, [](int k) {
    CycleRecord r = HardwareCycle(k);
    r.diag.fields.voltage = DiagnosticSource::kAbsent;
    return r;
  });
  EXPECT_EQ(s.electrical, Provenance::kAbsent);
  EXPECT_TRUE(std::isnan(s.energy_window_J));
  EXPECT_TRUE(std::isnan(s.voltage_saturation_fraction));
  const nlohmann::json j = nlohmann::json::parse(summary_json(HandWorked(), s));
  EXPECT_TRUE(j["power_mean_W"].is_null());
  EXPECT_FALSE(j.contains("power_mean_W_estimated"));
}

TEST(MetricsByHand, MeasuredTorqueGivesTheWorkWithoutAVoltage) {
  const Summary s = RunSeries(200, [](int k) {
    CycleRecord r = WalkCycle(k);
    r.diag.fields.voltage = DiagnosticSource::kAbsent;
    return r;
  });
  EXPECT_EQ(s.electrical, Provenance::kAbsent);  // V I needs V
  EXPECT_EQ(s.mechanical, Provenance::kMeasured);
  EXPECT_NEAR(s.cot_mechanical, 1.98 / (20.0 * 0.217), kTol);
  EXPECT_TRUE(std::isnan(s.cot));
}

TEST(MetricsByHand, ABackEndWithoutDiagnosticsMeasuresNone) {
  const Summary s = RunSeries(200, [](int k) {
    CycleRecord r = WalkCycle(k);
    r.has_diag = false;
    return r;
  });
  EXPECT_TRUE(std::isnan(s.mean_velocity_mps));
  EXPECT_TRUE(std::isnan(s.energy_window_J));
  EXPECT_TRUE(std::isnan(s.peak_torque_Nm));
  EXPECT_EQ(s.steps, 9) << "the controller's own count";
}

// --- Outcomes --------------------------------------------------------------------------------

TEST(Outcome, AFallWithTheLinkUpIsAFall) {
  const Summary s = RunSeries(200, [](int k) {
    CycleRecord r = WalkCycle(k);
    if (k >= 150) {
      r.state.walk_state = WalkState::kFallen;
      r.state.fault_flags = 0x4;
    }
    return r;
  });
  EXPECT_EQ(s.outcome, Outcome::kFell);
  EXPECT_TRUE(s.fell);
  EXPECT_EQ(s.outcome_reason, "the controller fell at t = 1.500 s, fault_flags 0x4");
  EXPECT_EQ(s.fault_flags, 0x4u);
}

TEST(Outcome, AControllerWhoseCodeFailedIsAFaultNotAFall) {
  const Summary s = RunSeries(200, [](int k) {
    CycleRecord r = WalkCycle(k);
    if (k >= 150) {
      r.state.walk_state = WalkState::kFallen;
      r.state.fault_flags = kFaultControllerFailed;
    }
    return r;
  });
  EXPECT_EQ(s.outcome, Outcome::kFault);
  EXPECT_FALSE(s.fell);
  EXPECT_THAT(s.outcome_reason, HasSubstr("the controller failed at t = 1.500 s"));
}

TEST(Outcome, AFallTheDeadLinkCausedIsAFault) {
  // The hardware latches a fault: link_ok false from t = 1.5 s; the controller falls to its safe
  // state on that cycle or the next.
  for (const int fall_at : {150, 151}) {
    const Summary s = RunSeries(200, [&](int k) {
      CycleRecord r = WalkCycle(k);
      r.obs.link_ok = k < 150;
      if (k >= fall_at) r.state.walk_state = WalkState::kFallen;
      return r;
    });
    EXPECT_EQ(s.outcome, Outcome::kFault) << fall_at;
    EXPECT_FALSE(s.fell) << fall_at;
    EXPECT_THAT(s.outcome_reason, HasSubstr("fault at t = 1.500 s, link_ok false"));
  }
}

TEST(Outcome, AFallBeforeTheLinkDiedIsAFall) {
  const Summary s = RunSeries(200, [](int k) {
    CycleRecord r = WalkCycle(k);
    r.obs.link_ok = k < 160;
    if (k >= 140) r.state.walk_state = WalkState::kFallen;
    return r;
  });
  EXPECT_EQ(s.outcome, Outcome::kFell);
}

TEST(Outcome, GroundTruthSeesACollapseTheControllerMissed) {
  const Summary s = RunSeries(200, [](int k) {
    CycleRecord r = WalkCycle(k);
    r.diag.collapsed = k >= 120;
    return r;
  });
  EXPECT_EQ(s.outcome, Outcome::kFell);
  EXPECT_TRUE(s.fell);
  EXPECT_THAT(s.outcome_reason, HasSubstr("collapsed at t = 1.200 s"));
}

TEST(Outcome, AStopRequestSaysWhetherTheOperatorOrAFaultEndedTheRun) {
  LoopResult loop;
  loop.end = LoopEnd::kStopRequested;
  loop.time_s = 1.5;
  loop.stop_kind = StopKind::kFault;
  loop.stop_reason = "link lost: no joint command";
  Summary s = RunSeries(150, WalkCycle, loop);
  EXPECT_EQ(s.outcome, Outcome::kFault);
  EXPECT_FALSE(s.fell);
  EXPECT_EQ(s.outcome_reason, "link lost: no joint command, at t = 1.500 s");

  loop.stop_kind = StopKind::kOperator;
  loop.stop_reason.clear();
  s = RunSeries(150, WalkCycle, loop);
  EXPECT_EQ(s.outcome, Outcome::kInterrupted);
  EXPECT_EQ(s.outcome_reason, "stopped by the operator, at t = 1.500 s");
  EXPECT_EQ(nlohmann::json::parse(summary_json(HandWorked(), s))["outcome"], "interrupted");
}

TEST(Outcome, TheBackEndsOwnFaultNamesAFaultAndTurnsAWalkIntoOne) {
  Summary walked = RunSeries(200, WalkCycle);
  attribute_backend_fault(walked, {}, "serial link lost: EIO");
  EXPECT_EQ(walked.outcome, Outcome::kFault);
  EXPECT_EQ(walked.outcome_reason, "the back-end: serial link lost: EIO");

  Summary fell = RunSeries(200, [](int k) {
    CycleRecord r = WalkCycle(k);
    if (k >= 150) r.state.walk_state = WalkState::kFallen;
    return r;
  });
  attribute_backend_fault(fell, {}, "a fault after the fall");
  EXPECT_EQ(fell.outcome, Outcome::kFell) << "the fall came first";
}

}  // namespace
}  // namespace stride::runtime

namespace stride::runtime {
namespace {

// The commands' result line: what a user reads first. No negative zero, "1 step", and a value
// that was not measured says so instead of printing nan.
TEST(ResultLine, ReadsAsASentence) {
  Summary s;
  s.outcome = Outcome::kWalked;
  s.duration_s = 20.0;
  s.steps = 57;
  s.mean_velocity_mps = 0.2314;
  s.velocity_desired_mps = 0.2;
  s.velocity_error_mps = 0.0314;
  EXPECT_EQ(
      result_line("rigid_walk", s),
      "rigid_walk: walked after 20.0 s, 57 steps, v = 0.231 m/s (desired 0.200, error 0.031)");
  s.steps = 1;
  s.mean_velocity_mps = -0.0001;
  s.velocity_desired_mps = 0.0;
  s.velocity_error_mps = 0.0001;
  EXPECT_EQ(result_line("x", s),
            "x: walked after 20.0 s, 1 step, v = 0.000 m/s (desired 0.000, error 0.000)");
  EXPECT_EQ(fixed3(-0.0004), "0.000");
  EXPECT_EQ(fixed3(-0.0006), "-0.001");
  EXPECT_EQ(fixed3(NAN), "none");
  s.outcome = Outcome::kFell;
  s.outcome_reason = "pitch";
  EXPECT_NE(result_line("x", s).find(" after 20.0 s (pitch), 1 step"), std::string::npos)
      << result_line("x", s);
}

}  // namespace
}  // namespace stride::runtime

// --- The fault verdict (docs/simulation.md, "Fault injection") ---------------------------------
//
// 6 s at 100 Hz, walking at a steady boom speed (0.16 m/s: 0.01 off v_des = 0.15, inside the
// 0.05 bound); a fault of type imu_nan acts on [2.0, 2.5) s. Each test changes what the back-end's
// FaultReport and the records say happened.
namespace stride::runtime {
namespace {

constexpr double kFaultStart = 2.0, kFaultEnd = 2.5;

FaultReport Injected() {
  FaultReport r;
  r.scheduled = 1;
  r.injected = 1;
  r.type = "imu_nan";
  r.start_s = kFaultStart;
  r.end_s = kFaultEnd;
  r.detectable_s = kFaultStart;
  return r;
}

/// speed_after: the boom speed from kFaultEnd on; link_down_k / fallen_k: the first cycle with
/// link_ok false / the controller fallen (-1: never).
CycleRecord SteadyCycle(int k, double speed_after = 0.16, int link_down_k = -1, int fallen_k = -1) {
  CycleRecord r;
  r.obs.time_s = Time(k);
  r.obs.link_ok = link_down_k < 0 || k < link_down_k;
  r.state.walk_state = fallen_k >= 0 && k >= fallen_k ? WalkState::kFallen : WalkState::kWalking;
  r.state.velocity_desired_mps = kVDes;
  r.has_diag = true;
  const double t = r.obs.time_s;
  r.diag.base_x_m = t < kFaultEnd ? 0.16 * t : 0.16 * kFaultEnd + speed_after * (t - kFaultEnd);
  return r;
}

Summary FaultSeries(const FaultReport& report, const std::function<CycleRecord(int)>& cycle,
                    int cycles = 600) {
  MetricsAccumulator m(Setup());
  m.begin({});
  for (int k = 0; k < cycles; ++k) m.write(cycle(k));
  return m.finish(cycles * kDt, 1.0, {}, &report);
}

TEST(FaultVerdict, SafeStateWithin50MillisecondsOfTheFaultBeingDetectable) {
  FaultReport r = Injected();
  r.host_detected_s = 2.01;
  r.host_reason = "implausible sensor: IMU value is NaN";
  r.safe_state_s = 2.04;
  const Summary s = FaultSeries(r, [](int k) { return SteadyCycle(k, 0.0, 201, 201); });
  ASSERT_TRUE(s.has_faults);
  const FaultTrial& f = s.faults;
  EXPECT_EQ(f.handled, FaultHandling::kSafeState) << f.handled_reason;
  EXPECT_EQ(f.type, "imu_nan");
  EXPECT_DOUBLE_EQ(f.detected_s, 2.01);
  EXPECT_EQ(f.detected_by, "host");
  EXPECT_EQ(f.reason, "implausible sensor: IMU value is NaN");
  EXPECT_NEAR(f.safe_state_latency_s, 0.04, kTol);
  EXPECT_TRUE(std::isnan(f.recovery_speed_error_mps)) << "not walked on: not measured";
  // The safe state the host's fault caused is the run's outcome, named by the host.
  EXPECT_EQ(s.outcome, Outcome::kFault);
  EXPECT_EQ(s.outcome_reason, "the back-end: implausible sensor: IMU value is NaN");
  const nlohmann::json j = nlohmann::json::parse(summary_json(HandWorked(), s));
  const nlohmann::json& fj = j["faults"];
  EXPECT_EQ(fj["handled"], "safe_state");
  EXPECT_EQ(fj["type"], "imu_nan");
  EXPECT_EQ(fj["injected"], 1);
  EXPECT_DOUBLE_EQ(fj["start_s"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(fj["detected_s"].get<double>(), 2.01);
  EXPECT_DOUBLE_EQ(fj["safe_state_s"].get<double>(), 2.04);
  EXPECT_TRUE(fj["recovery_window_s"].is_null());
  EXPECT_TRUE(fj["recovery_speed_error_mps"].is_null());
  EXPECT_TRUE(j["windows"].contains("fault_recovery"));
}

TEST(FaultVerdict, FiftyMillisecondsIsInTimeAndLaterIsUnhandled) {
  for (const double latency : {0.05, 0.06}) {
    FaultReport r = Injected();
    r.firmware_detected_s = 2.0 + latency;
    r.firmware_reason = "FAULT watchdog";
    r.safe_state_s = 2.0 + latency;
    const Summary s = FaultSeries(r, [](int k) { return SteadyCycle(k, 0.0, 207, 207); });
    EXPECT_EQ(s.faults.detected_by, "motor_controller");
    EXPECT_EQ(s.faults.handled,
              latency <= 0.05 ? FaultHandling::kSafeState : FaultHandling::kUnhandled)
        << latency << ": " << s.faults.handled_reason;
  }
  FaultReport late = Injected();
  late.safe_state_s = 2.06;
  const Summary s = FaultSeries(late, [](int k) { return SteadyCycle(k, 0.0, 207, 207); });
  EXPECT_THAT(s.faults.handled_reason, HasSubstr("60.0 ms after the fault was detectable"));
}

TEST(FaultVerdict, WalkingOnAtItsSpeedAfterTheFaultIsARecovery) {
  const Summary s = FaultSeries(Injected(), [](int k) { return SteadyCycle(k); });
  const FaultTrial& f = s.faults;
  EXPECT_EQ(s.outcome, Outcome::kWalked);
  EXPECT_EQ(f.handled, FaultHandling::kRecovered) << f.handled_reason;
  EXPECT_TRUE(std::isnan(f.detected_s));
  EXPECT_TRUE(f.detected_by.empty());
  // From the fault's end to the last cycle (5.99 s, less than 10 s after it): 0.16 m/s.
  EXPECT_DOUBLE_EQ(f.recovery_window_start_s, 2.5);
  EXPECT_DOUBLE_EQ(f.recovery_window_end_s, 5.99);
  EXPECT_NEAR(f.recovery_speed_error_mps, 0.01, 1e-9);
  const nlohmann::json j = nlohmann::json::parse(summary_json(HandWorked(), s));
  EXPECT_EQ(j["faults"]["handled"], "recovered");
  EXPECT_TRUE(j["faults"]["detected_s"].is_null());
  EXPECT_TRUE(j["faults"]["detected_by"].is_null());
  EXPECT_TRUE(j["faults"]["safe_state_s"].is_null());
}

TEST(FaultVerdict, WalkingOnOffItsSpeedIsUnhandled) {
  // 0.21 m/s after the fault: 0.06 off, beyond the 0.05 bound.
  const Summary s = FaultSeries(Injected(), [](int k) { return SteadyCycle(k, 0.21); });
  EXPECT_EQ(s.faults.handled, FaultHandling::kUnhandled);
  EXPECT_NEAR(s.faults.recovery_speed_error_mps, 0.06, 1e-9);
  EXPECT_THAT(s.faults.handled_reason, HasSubstr("0.060 m/s off the desired"));
}

TEST(FaultVerdict, AFaultThatLastsToTheEndIsJudgedFromItsStart) {
  FaultReport r = Injected();
  r.end_s = std::numeric_limits<double>::infinity();
  const Summary s = FaultSeries(r, [](int k) { return SteadyCycle(k); });
  EXPECT_EQ(s.faults.handled, FaultHandling::kRecovered);
  EXPECT_DOUBLE_EQ(s.faults.recovery_window_start_s, 2.0);
  EXPECT_TRUE(nlohmann::json::parse(summary_json(HandWorked(), s))["faults"]["end_s"].is_null());
}

TEST(FaultVerdict, TheControllersOwnFallIsADetectionButNoTimelySafeState) {
  // Nothing below the controller noticed; the robot fell a second later and the controller damped
  // its motors: the stack saw it, but far too late.
  FaultReport r = Injected();
  r.safe_state_s = 3.01;
  const Summary s = FaultSeries(r, [](int k) { return SteadyCycle(k, 0.0, -1, 300); });
  EXPECT_EQ(s.outcome, Outcome::kFell);
  EXPECT_EQ(s.faults.detected_by, "controller");
  EXPECT_DOUBLE_EQ(s.faults.detected_s, 3.0);
  EXPECT_EQ(s.faults.handled, FaultHandling::kUnhandled);
  // And a fall with the motors never reaching the safe state is unhandled too.
  const Summary never = FaultSeries(Injected(), [](int k) {
    CycleRecord c = SteadyCycle(k, 0.0);
    c.diag.collapsed = k >= 350;
    return c;
  });
  EXPECT_EQ(never.faults.handled, FaultHandling::kUnhandled);
  EXPECT_THAT(never.faults.handled_reason, HasSubstr("never reached the safe state"));
}

TEST(FaultVerdict, NoVerdictWithoutAFairTrial) {
  // The run ended before the fault's start.
  FaultReport early = Injected();
  early.injected = 0;
  early.detectable_s = NAN;
  Summary s = FaultSeries(
      early, [](int k) { return SteadyCycle(k); }, 150);
  EXPECT_EQ(s.faults.handled, FaultHandling::kNotJudged);
  EXPECT_THAT(s.faults.handled_reason, HasSubstr("before the fault's start"));
  EXPECT_TRUE(nlohmann::json::parse(summary_json(HandWorked(), s))["faults"]["handled"].is_null());
  // The robot had fallen before the fault started.
  FaultReport r = Injected();
  r.safe_state_s = 2.0;
  s = FaultSeries(r, [](int k) { return SteadyCycle(k, 0.0, -1, 100); });
  EXPECT_EQ(s.faults.handled, FaultHandling::kNotJudged);
  EXPECT_THAT(s.faults.handled_reason, HasSubstr("had failed at t = 1.000 s"));
  // The run ended 1.49 s after the fault: too soon to call it a recovery.
  FaultReport late = Injected();
  late.start_s = 4.0;
  late.end_s = 4.5;
  s = FaultSeries(late, [](int k) { return SteadyCycle(k); });
  EXPECT_EQ(s.faults.handled, FaultHandling::kNotJudged);
  EXPECT_THAT(s.faults.handled_reason, HasSubstr("ended 1.49 s after the fault"));
}

TEST(FaultVerdict, ARunWithoutScheduledFaultsHasNoFaultsBlock) {
  FaultReport none;  // what the simulation reports with sim.faults: []
  const Summary s = FaultSeries(none, [](int k) { return SteadyCycle(k); });
  EXPECT_FALSE(s.has_faults);
  const nlohmann::json j = nlohmann::json::parse(summary_json(HandWorked(), s));
  EXPECT_FALSE(j.contains("faults"));
  EXPECT_FALSE(j["windows"].contains("fault_recovery"));
}

}  // namespace
}  // namespace stride::runtime
