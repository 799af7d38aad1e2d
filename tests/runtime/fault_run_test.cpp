// Fault trials as `stride sim rigid_walk --set sim.faults=[...]` runs them: one short simulated
// walk per fault class with the fault injected mid-walk, and what summary.json's `faults` must say
// -- the safe state within 50 ms of the fault being detectable, or a recovery (walked on, tracking
// its speed). Then the validation of `sim.faults` as a user meets it: one line naming the key and
// what is allowed. Lockstep and seeded: every number here is the same on every run of a build.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "builtin/builtin.hpp"
#include "config/config.hpp"
#include "cycles_csv.hpp"
#include "runtime/scenario.hpp"

namespace stride::runtime {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Sets = std::vector<std::pair<std::string, std::string>>;

const fs::path kRigidWalk = fs::path(STRIDE_CONFIG_DIR) / "scenarios" / "rigid_walk.yaml";
// rigid_walk walks from 2.65 s; the faults come at 3.5 s, into the fourth step, and the runs last
// long enough for the 2 s a recovery needs after a 0.5 s fault.
constexpr double kRun_s = 7.0;

Scenario WithFault(const std::string& fault, double duration_s = kRun_s) {
  return load_scenario(kRigidWalk, Sets{{"scenario.duration_s", std::to_string(duration_s)},
                                        {"sim.faults", "[" + fault + "]"}});
}

Summary Trial(const std::string& fault) {
  return builtin::run_simulation(WithFault(fault), "").summary;
}

std::string Describe(const Summary& s) {
  const FaultTrial& f = s.faults;
  std::ostringstream o;
  o << s.outcome_reason << " | " << name(f.handled) << ": " << f.handled_reason << " | detectable "
    << f.detectable_s << ", detected " << f.detected_s << " by '" << f.detected_by << "', safe "
    << f.safe_state_s;
  return o.str();
}

/// The stack caught it: `by` latched a fault, the motors were damped or braked within 50 ms of
/// the fault being detectable, and the run is a fault, not a walk.
void ExpectSafeState(const Summary& s, const std::string& by) {
  ASSERT_TRUE(s.has_faults);
  const FaultTrial& f = s.faults;
  EXPECT_EQ(f.handled, FaultHandling::kSafeState) << Describe(s);
  EXPECT_EQ(f.detected_by, by) << Describe(s);
  EXPECT_TRUE(std::isfinite(f.detectable_s)) << Describe(s);
  EXPECT_GE(f.detected_s, f.detectable_s - 1e-9) << Describe(s);
  EXPECT_GE(f.safe_state_s, f.detected_s - 1e-9) << Describe(s);
  EXPECT_LE(f.safe_state_latency_s, kSafeStateDeadline_s + 1e-9) << Describe(s);
  EXPECT_EQ(s.outcome, Outcome::kFault) << Describe(s);
  EXPECT_FALSE(s.fell);
}

/// Nothing below the controller noticed, and the robot walked on at its speed.
void ExpectRecovered(const Summary& s) {
  ASSERT_TRUE(s.has_faults);
  const FaultTrial& f = s.faults;
  EXPECT_EQ(f.handled, FaultHandling::kRecovered) << Describe(s);
  EXPECT_TRUE(std::isfinite(f.detectable_s)) << "the fault reached the stack: " << Describe(s);
  EXPECT_TRUE(std::isnan(f.detected_s)) << Describe(s);
  EXPECT_TRUE(std::isnan(f.safe_state_s)) << Describe(s);
  EXPECT_EQ(s.outcome, Outcome::kWalked) << Describe(s);
  EXPECT_LE(f.recovery_speed_error_mps, kRecoverySpeedBound_mps) << Describe(s);
  EXPECT_GE(f.recovery_window_end_s - f.recovery_window_start_s, kRecoveryWindowMin_s - 2e-3);
}

// ---- 1. encoders ------------------------------------------------------------------------------

// 200 counts (0.63 rad) in one firmware sample: the firmware's velocity estimate saturates near
// 32.8 rad/s, above the host's 30 rad/s plausibility limit.
TEST(FaultRun, EncoderGlitchOfAFewHundredCountsFailsThePlausibilityCheck) {
  const Summary s = Trial("{type: encoder_glitch, joint: right_knee, start_s: 3.5, counts: 200}");
  ExpectSafeState(s, "host");
  EXPECT_THAT(s.faults.reason, HasSubstr("implausible sensor: right_knee speed"));
  EXPECT_DOUBLE_EQ(s.faults.end_s, 3.5) << "a one-off";
  EXPECT_THAT(s.outcome_reason, HasSubstr("the back-end: implausible sensor: right_knee"));
}

// A fifth of a hip's edges lost for 0.5 s: its zero drifts by a few counts, which the plausibility
// check cannot see (by design: it is a slow error), and the walk absorbs.
TEST(FaultRun, EncoderLosingAFifthOfItsEdgesIsRecovered) {
  ExpectRecovered(
      Trial("{type: encoder_lost_counts, joint: left_hip, start_s: 3.5, duration_s: 0.5, "
            "fraction: 0.2}"));
}

// ---- 2. IMUs ----------------------------------------------------------------------------------

// imu_max_failed_reads (3) failed reads in a row: the host's IMU-lost check, 2 ms after the
// first failed read.
TEST(FaultRun, ImuDropoutIsALostImuAfterThreeFailedReads) {
  const Summary s = Trial("{type: imu_dropout, imu: pelvis, start_s: 3.5, duration_s: 0.5}");
  ExpectSafeState(s, "host");
  EXPECT_THAT(s.faults.reason, HasSubstr("pelvis IMU: 3 reads failed in a row"));
  EXPECT_NEAR(s.faults.detected_s - s.faults.detectable_s, 0.002, 1e-9);
}

TEST(FaultRun, ImuNanIsCaughtOnTheCycleItArrives) {
  const Summary s = Trial("{type: imu_nan, imu: boom, start_s: 3.5, duration_s: 0.5}");
  ExpectSafeState(s, "host");
  EXPECT_EQ(s.faults.reason, "implausible sensor: IMU value is NaN");
  EXPECT_NEAR(s.faults.detected_s, s.faults.detectable_s, 1e-9);
}

// A small gyro bias step is what a warm chip does: nothing can tell it from a pitch rate, so the
// honest result is a recovery (or not); here the pitch filter's integral takes it out.
TEST(FaultRun, SmallGyroBiasStepIsUndetectableAndRecovered) {
  const Summary s = Trial("{type: imu_bias, imu: pelvis, start_s: 3.5, gyro_radps: 0.01}");
  ExpectRecovered(s);
  EXPECT_TRUE(std::isinf(s.faults.end_s)) << "lasts to the end of the run";
  EXPECT_DOUBLE_EQ(s.faults.recovery_window_start_s, 3.5) << "judged from its start";
}

// A bias beyond the 500 dps range pins the reading at full scale: the host's saturation check.
TEST(FaultRun, GyroBiasBeyondTheRangeSaturatesTheGyro) {
  const Summary s = Trial("{type: imu_bias, imu: pelvis, start_s: 3.5, gyro_radps: 9.0}");
  ExpectSafeState(s, "host");
  EXPECT_EQ(s.faults.reason, "pelvis IMU: gyro saturated");
}

// ---- 3. contact switches ----------------------------------------------------------------------

// Chatter of pulses up to 2 ms at 50 Hz for 1 s: the host's 4 ms debouncer lets none through as
// a contact change of its own -- every debounced stance or swing in the window lasts a step --
// and the walk goes on.
TEST(FaultRun, BouncingSwitchIsAbsorbedByTheDebouncer) {
  const fs::path dir = fs::path(::testing::TempDir()) / "stride_fault_run_bounce";
  fs::remove_all(dir);
  const Summary s =
      builtin::run_simulation(WithFault("{type: contact_bounce, foot: left, start_s: 3.5, "
                                        "duration_s: 1.0, rate_hz: 50, pulse_s: 0.002}"),
                              dir)
          .summary;
  ExpectRecovered(s);
  const testing_support::CyclesCsv csv = testing_support::ReadCyclesCsv(dir / "cycles.csv");
  int changes = 0;
  double last_change_s = NAN, shortest_s = 1e9;
  for (std::size_t r = 1; r < csv.rows.size(); ++r) {
    const double t = csv.at(r, "time_s");
    if (t < 3.5 || t > 4.6 || csv.at(r, "contact_left") == csv.at(r - 1, "contact_left")) continue;
    if (!std::isnan(last_change_s)) shortest_s = std::min(shortest_s, t - last_change_s);
    last_change_s = t;
    ++changes;
  }
  EXPECT_GE(changes, 3) << "it kept stepping";
  EXPECT_GT(shortest_s, 0.1) << "a change that lasts less than a step is chatter let through";
}

// A switch stuck closed through a swing: the H-LIP's step timer ends the step, and the walk
// recovers. The host has no check that could see it (a pressed switch is a pressed switch).
TEST(FaultRun, SwitchStuckClosedForHalfASecondIsRecovered) {
  ExpectRecovered(
      Trial("{type: contact_stuck, foot: left, start_s: 3.5, duration_s: 0.5, state: closed}"));
}

// ---- 4. link and controller -------------------------------------------------------------------

// No command for 50 ms: the motor controller's watchdog brakes the motors (48 ms after the first
// frame that did not come: the last one came a link period before it); the host sees the latched
// fault in the next telemetry frame.
TEST(FaultRun, StalledControllerTripsTheMotorControllersWatchdog) {
  const Summary s = Trial("{type: controller_stall, start_s: 3.5, duration_s: 0.2}");
  ExpectSafeState(s, "motor_controller");
  EXPECT_EQ(s.faults.reason, "FAULT watchdog");
  EXPECT_NEAR(s.faults.safe_state_latency_s, 0.048, 1e-9);
  EXPECT_THAT(s.outcome_reason, HasSubstr("firmware fault latched: FAULT watchdog"));
}

TEST(FaultRun, DeadControllerTripsTheWatchdogForGood) {
  const Summary s = Trial("{type: controller_dead, start_s: 3.5}");
  ExpectSafeState(s, "motor_controller");
  EXPECT_TRUE(std::isinf(s.faults.end_s));
}

TEST(FaultRun, EveryCommandFrameLostIsAWatchdogFault) {
  ExpectSafeState(Trial("{type: link_loss, start_s: 3.5, duration_s: 0.5, fraction: 1.0}"),
                  "motor_controller");
}

// 30 % of the frames lost: the firmware extrapolates q_des between the ones that arrive, and
// never goes 50 ms without one.
TEST(FaultRun, ThirtyPercentFrameLossIsRecovered) {
  ExpectRecovered(Trial("{type: link_loss, start_s: 3.5, duration_s: 0.5, fraction: 0.3}"));
}

TEST(FaultRun, CommandsDelayedPastTheWatchdogTripIt) {
  ExpectSafeState(Trial("{type: link_delay, start_s: 3.5, duration_s: 0.5, delay_s: 0.06}"),
                  "motor_controller");
}

TEST(FaultRun, CommandsDelayed20MillisecondsAreRecovered) {
  ExpectRecovered(Trial("{type: link_delay, start_s: 3.5, duration_s: 0.5, delay_s: 0.02}"));
}

// ---- the run folder ---------------------------------------------------------------------------

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(FaultRun, SummaryJsonReportsTheFirstFaultAndCyclesCsvItsState) {
  const fs::path dir = fs::path(::testing::TempDir()) / "stride_fault_run_folder";
  fs::remove_all(dir);
  // Two faults: the first to start is the one reported.
  const Scenario scenario =
      load_scenario(kRigidWalk, Sets{{"scenario.duration_s", "4.0"},
                                     {"sim.faults",
                                      "[{type: controller_dead, start_s: 3.8}, {type: imu_nan, "
                                      "imu: pelvis, start_s: 3.6, duration_s: 0.1}]"}});
  builtin::run_simulation(scenario, dir);
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir / "summary.json"));
  EXPECT_EQ(j["outcome"], "fault");
  const nlohmann::json& f = j["faults"];
  EXPECT_EQ(f["scheduled"], 2);
  EXPECT_EQ(f["injected"], 2);
  EXPECT_EQ(f["type"], "imu_nan");
  EXPECT_DOUBLE_EQ(f["start_s"].get<double>(), 3.6);
  EXPECT_NEAR(f["end_s"].get<double>(), 3.7, 1e-12);
  EXPECT_EQ(f["handled"], "safe_state");
  EXPECT_EQ(f["detected_by"], "host");
  for (const char* key : {"detectable_s", "detected_s", "safe_state_s", "safe_state_latency_s"}) {
    EXPECT_TRUE(f[key].is_number()) << key;
  }
  EXPECT_TRUE(f["recovery_window_s"].is_null());
  EXPECT_THAT(ReadFile(dir / "report.md"),
              HasSubstr("| first injected fault | imu_nan at 3.600 s"));
  // The stack's state per cycle: the fault acting, the host's latch, the motors' safe state.
  const testing_support::CyclesCsv csv = testing_support::ReadCyclesCsv(dir / "cycles.csv");
  double active_from = NAN, host_from = NAN, safe_from = NAN;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const double t = csv.at(r, "time_s");
    if (std::isnan(active_from) && csv.at(r, "fault_active") == 1.0) active_from = t;
    if (std::isnan(host_from) && csv.at(r, "host_fault") == 1.0) host_from = t;
    if (std::isnan(safe_from) && t > 1.0 && csv.at(r, "motors_safe") == 1.0) safe_from = t;
  }
  EXPECT_NEAR(active_from, 3.6, 1e-9);
  EXPECT_NEAR(host_from, f["detected_s"].get<double>(), 1e-9);
  EXPECT_NEAR(safe_from, f["safe_state_s"].get<double>() + 1e-3, 1e-9)
      << "a record shows the state the last write left";
}

TEST(FaultRun, RandomFaultsAreTheSameOnEveryRunOfASeed) {
  const std::string fault = "{type: link_loss, start_s: 3.5, duration_s: 0.5, fraction: 0.3}";
  const fs::path a = fs::path(::testing::TempDir()) / "stride_fault_run_seed_a";
  const fs::path b = fs::path(::testing::TempDir()) / "stride_fault_run_seed_b";
  fs::remove_all(a);
  fs::remove_all(b);
  builtin::run_simulation(WithFault(fault, 4.5), a);
  builtin::run_simulation(WithFault(fault, 4.5), b);
  const std::string csv = ReadFile(a / "cycles.csv");
  EXPECT_EQ(csv, ReadFile(b / "cycles.csv"));
  // And the fault did something: the run differs from the same seed without it.
  const fs::path c = fs::path(::testing::TempDir()) / "stride_fault_run_seed_c";
  fs::remove_all(c);
  builtin::run_simulation(load_scenario(kRigidWalk, Sets{{"scenario.duration_s", "4.5"}}), c);
  EXPECT_NE(csv, ReadFile(c / "cycles.csv"));
}

// ---- validation -------------------------------------------------------------------------------

std::string ConfigErrorOf(const std::string& faults) {
  try {
    const Scenario s = load_scenario(kRigidWalk, Sets{{"sim.faults", faults}});
    builtin::validate(builtin::make_registry(), s);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(FaultConfig, UnknownFaultTypeNamesTheKeyAndTheTypes) {
  EXPECT_THAT(ConfigErrorOf("[{type: imu_explodes, start_s: 1}]"),
              HasSubstr("--set: sim.faults.0.type: 'imu_explodes' is not allowed, must be one "
                        "of: encoder_glitch, encoder_lost_counts, imu_dropout"));
}

TEST(FaultConfig, BadJointNameListsTheJoints) {
  EXPECT_THAT(ConfigErrorOf("[{type: encoder_glitch, joint: right_ankle, start_s: 1, counts: 10}]"),
              HasSubstr("--set: sim.faults.0.joint: 'right_ankle' is not allowed, must be one of: "
                        "right_hip, right_knee, left_hip, left_knee"));
}

TEST(FaultConfig, NegativeDurationGivesTheAllowedRange) {
  EXPECT_THAT(ConfigErrorOf("[{type: imu_dropout, imu: pelvis, start_s: 1, duration_s: -0.5}]"),
              HasSubstr("--set: sim.faults.0.duration_s: -0.5 out of range, must be a number in "
                        "[0.001, 36000]"));
}

TEST(FaultConfig, KeysOfAnotherTypeAndMissingKeysAreErrors) {
  // counts belongs to encoder_glitch: on an IMU fault it is an unknown key, found before the run.
  EXPECT_THAT(
      ConfigErrorOf("[{type: imu_dropout, imu: pelvis, start_s: 1, duration_s: 1, counts: 5}]"),
      HasSubstr("--set: sim.faults.0.counts: unknown key"));
  EXPECT_THAT(ConfigErrorOf("[{type: contact_stuck, foot: left, start_s: 1, duration_s: 1}]"),
              HasSubstr("sim.faults.0.state: missing (expected one of open, closed)"));
  EXPECT_THAT(ConfigErrorOf("[{type: link_loss, start_s: 1, duration_s: 1, fraction: 0}]"),
              HasSubstr("sim.faults.0.fraction: must be above 0"));
  EXPECT_THAT(ConfigErrorOf("[{type: link_delay, start_s: 1, duration_s: 1, delay_s: 0.0025}]"),
              HasSubstr("sim.faults.0.delay_s: must be a whole number of control periods"));
  EXPECT_THAT(ConfigErrorOf("[{type: imu_bias, imu: boom, start_s: 1, accel_mps2: [1, 0, 0]}]"),
              HasSubstr("sim.faults.0.accel_mps2: the boom IMU's accelerometer is not simulated"));
  EXPECT_THAT(ConfigErrorOf("[{type: imu_bias, imu: pelvis, start_s: 1}]"),
              HasSubstr("needs a nonzero gyro_radps or accel_mps2"));
  EXPECT_THAT(ConfigErrorOf("[{type: encoder_glitch, joint: left_knee, start_s: 1, counts: 0}]"),
              HasSubstr("sim.faults.0.counts: must not be 0"));
  EXPECT_EQ(ConfigErrorOf("[]"), "no error");
}

}  // namespace
}  // namespace stride::runtime
