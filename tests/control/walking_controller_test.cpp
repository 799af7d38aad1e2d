// The walking controller's state machine and safety, driven by synthetic Observations (no
// MuJoCo): the joints are a perfect kinematic plant (the measured angles are the last commanded
// q_des), the pelvis stays level, and the test sets the contact switches as a user's robot would.
#include "control/walking_controller.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "config/config.hpp"
#include "model/robot_description.hpp"

namespace stride::control {
namespace {

using ::testing::HasSubstr;

constexpr char kControllerYaml[] = STRIDE_CONFIG_DIR "/controller/hlip_walk.yaml";

WalkingParams DefaultParams() {
  const config::Config cfg = config::Config::load_file(kControllerYaml);
  return parse_walking_params(cfg.section(""));
}

class WalkingControllerTest : public ::testing::Test {
 protected:
  void SetUp() override { Start(); }

  /// (Re)creates the controller with `params` and resets it, held in the air with bent knees.
  void Start() {
    controller.emplace(robot, params);
    dt = 1.0 / params.rate_hz;
    tick = 0;
    obs = Observation{};
    obs.joint_position_rad = {-0.4, 0.8, -0.4, 0.8};
    controller->reset(obs);
  }

  /// One control tick with the given contact switches; feeds the command back as the measurement.
  JointCommand Tick(bool right, bool left) {
    if (tick > 100000) {
      ADD_FAILURE() << "test ran away";
      throw std::runtime_error("runaway");
    }
    ++tick;
    obs.time_s = static_cast<double>(tick) * dt;
    obs.contact_right = right;
    obs.contact_left = left;
    const JointCommand cmd = controller->update(obs);
    if (cmd.mode == JointMode::kActive && !hold_joints) {
      obs.joint_position_rad = cmd.q_des_rad;
      obs.joint_velocity_radps = cmd.qd_des_radps;
    }
    return cmd;
  }

  const ControllerState& State() const { return controller->state(); }
  const WalkerTelemetry& Telemetry() const { return controller->walker_telemetry(); }
  double T() const { return static_cast<double>(tick) * dt; }

  /// Ticks with both feet down until the controller walks; returns the tick count it took.
  int TouchDownAndWalk() {
    int n = 0;
    while (State().walk_state != WalkState::kWalking && n < 10000) {
      Tick(true, true);
      ++n;
    }
    EXPECT_EQ(State().walk_state, WalkState::kWalking);
    return n;
  }

  /// Ticks with only the stance foot's switch closed for `seconds`.
  void SingleStance(double seconds) {
    const int n = static_cast<int>(std::lround(seconds / dt));
    for (int i = 0; i < n; ++i) {
      const bool right = State().stance == Side::kRight;
      Tick(right, !right);
    }
  }

  void ExpectFallen(const JointCommand& cmd, std::uint32_t fault) {
    EXPECT_EQ(State().walk_state, WalkState::kFallen);
    EXPECT_EQ(cmd.mode, JointMode::kDamping);
    for (double kd : cmd.kd_Nms_per_rad) EXPECT_EQ(kd, params.damping_kd_Nms_per_rad);
    EXPECT_NE(State().fault_flags & fault, 0u) << "fault_flags " << State().fault_flags;
  }

  model::RobotDescription robot =
      model::load_robot_description(STRIDE_CONFIG_DIR "/robot/stride.yaml");
  WalkingParams params = DefaultParams();
  std::optional<WalkingController> controller;
  Observation obs;
  bool hold_joints = false;  ///< the joints stay where they are (a foot held by the ground)
  double dt = 0.001;
  long tick = 0;
};

TEST_F(WalkingControllerTest, StartsInHoldAndHoldsPostureInTheAir) {
  EXPECT_EQ(State().walk_state, WalkState::kHold);
  for (int i = 0; i < 200; ++i) {
    const JointCommand cmd = Tick(false, false);
    ASSERT_EQ(cmd.mode, JointMode::kActive);
    ASSERT_EQ(State().walk_state, WalkState::kHold) << "at t = " << T();
  }
  EXPECT_TRUE(Telemetry().values[kTelIkOk] == 1.0);
  EXPECT_EQ(State().steps, 0);
  // The standing posture: feet foot_spacing_m apart, COM between them at the walking height.
  const double spacing = params.hold_foot_spacing_m;
  EXPECT_NEAR(Telemetry().output_actual(kComZ), params.hlip.z0_m, 1e-6);
  EXPECT_NEAR(Telemetry().output_actual(kComX), 0.5 * spacing, 1e-6);
  EXPECT_NEAR(Telemetry().output_actual(kSwingX), spacing, 1e-6);
  EXPECT_NEAR(Telemetry().output_actual(kSwingZ), 0.0, 1e-6);
  EXPECT_NEAR(Telemetry().output_actual(kPitch), params.pitch_desired_rad, 1e-12);
}

TEST_F(WalkingControllerTest, FootContactMovesHoldToTouchdown) {
  for (int i = 0; i < 50; ++i) Tick(false, false);
  ASSERT_EQ(State().walk_state, WalkState::kHold);
  Tick(false, true);  // either switch is enough
  EXPECT_EQ(State().walk_state, WalkState::kTouchdown);
}

// Standing: settle_s, then the weight shift over the first stance foot; the walk starts when
// the measured COM reaches the shift's end or, as here where the measurement never moves, one
// shift duration late.
TEST_F(WalkingControllerTest, WalksAfterSettleTimeAndWeightShift) {
  ASSERT_GT(params.weight_shift_s, 0.0);
  for (int i = 0; i < 50; ++i) Tick(false, false);
  Tick(true, true);
  ASSERT_EQ(State().walk_state, WalkState::kTouchdown);
  const double t_touchdown = T();
  while (T() < t_touchdown + params.settle_s - 2.5 * dt) {
    Tick(true, true);
    ASSERT_EQ(State().walk_state, WalkState::kTouchdown) << "walked early at t = " << T();
  }
  // The shift's end is reached (the fixture's COM may already be within the trigger) or given up
  // one shift duration late.
  const double t_latest = params.settle_s + 2.0 * params.weight_shift_s;
  while (State().walk_state != WalkState::kWalking && T() < t_touchdown + t_latest + 5 * dt) {
    Tick(true, true);
  }
  EXPECT_EQ(State().walk_state, WalkState::kWalking);
  EXPECT_GE(T() - t_touchdown, params.settle_s - 1.5 * dt);
  EXPECT_LE(T() - t_touchdown, t_latest + 1.5 * dt);
  EXPECT_EQ(State().stance, params.first_stance);
  EXPECT_EQ(State().steps, 0);
}

// A touchdown switch that opens again (a bounce) does not send the robot back to hold.
TEST_F(WalkingControllerTest, TouchdownIsNotUndoneByABounce) {
  Tick(true, false);
  ASSERT_EQ(State().walk_state, WalkState::kTouchdown);
  Tick(false, false);
  EXPECT_EQ(State().walk_state, WalkState::kTouchdown);
}

class NonFiniteObservationTest : public WalkingControllerTest,
                                 public ::testing::WithParamInterface<int> {};

// Any non-finite measurement (a broken sensor read) is a fault: damping, flag set, latched.
TEST_P(NonFiniteObservationTest, FallsIntoDampingAndLatches) {
  TouchDownAndWalk();
  SingleStance(0.05);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Observation bad = obs;
  bad.time_s = T() + dt;
  switch (GetParam()) {
    case 0:
      bad.joint_position_rad[kLeftKnee] = nan;
      break;
    case 1:
      bad.joint_velocity_radps[kRightHip] = std::numeric_limits<double>::infinity();
      break;
    case 2:
      bad.pelvis_pitch_rad = nan;
      break;
    case 3:
      bad.pelvis_pitch_rate_radps = nan;
      break;
    case 4:
      bad.boom_forward_speed_mps = nan;
      break;
    case 5:
      bad.time_s = nan;
      break;
  }
  ExpectFallen(controller->update(bad), kFaultObservation);
  // Latched: good measurements afterwards do not bring the motors back.
  for (int i = 0; i < 20; ++i) {
    const JointCommand cmd = Tick(true, true);
    ASSERT_EQ(cmd.mode, JointMode::kDamping);
  }
  EXPECT_EQ(State().walk_state, WalkState::kFallen);
}
INSTANTIATE_TEST_SUITE_P(EachField, NonFiniteObservationTest, ::testing::Range(0, 6));

TEST_F(WalkingControllerTest, NanObservationInHoldFalls) {
  Tick(false, false);
  Observation bad = obs;
  bad.time_s = T() + dt;
  bad.joint_position_rad[kRightHip] = std::numeric_limits<double>::quiet_NaN();
  ExpectFallen(controller->update(bad), kFaultObservation);
}

TEST_F(WalkingControllerTest, LostLinkFalls) {
  TouchDownAndWalk();
  Observation lost = obs;
  lost.time_s = T() + dt;
  lost.link_ok = false;
  ExpectFallen(controller->update(lost), kFaultObservation);
}

// Just inside the limit the pitch check does not trip. (The synthetic plant does not tilt the
// legs back under the pelvis, so other checks, e.g. COM height, may; only the pitch bit matters.)
TEST_F(WalkingControllerTest, PitchInsideLimitDoesNotTripPitchFault) {
  TouchDownAndWalk();
  SingleStance(0.02);
  obs.pelvis_pitch_rad = params.pitch_desired_rad + params.pitch_limit_rad - 0.01;
  SingleStance(0.001);
  EXPECT_EQ(State().fault_flags & kFaultPitch, 0u);
  obs.pelvis_pitch_rad = params.pitch_desired_rad - params.pitch_limit_rad + 0.01;
  SingleStance(0.001);
  EXPECT_EQ(State().fault_flags & kFaultPitch, 0u);
}

TEST_F(WalkingControllerTest, PitchBeyondLimitFalls) {
  TouchDownAndWalk();
  SingleStance(0.02);
  ASSERT_EQ(State().walk_state, WalkState::kWalking);
  // Just beyond the limit (nose down): fallen with the pitch fault.
  obs.pelvis_pitch_rad = params.pitch_desired_rad + params.pitch_limit_rad + 0.01;
  const bool right = State().stance == Side::kRight;
  ExpectFallen(Tick(right, !right), kFaultPitch);
}

TEST_F(WalkingControllerTest, NegativePitchBeyondLimitFalls) {
  TouchDownAndWalk();
  obs.pelvis_pitch_rad = params.pitch_desired_rad - params.pitch_limit_rad - 0.01;
  const bool right = State().stance == Side::kRight;
  ExpectFallen(Tick(right, !right), kFaultPitch);
}

// A swing foot that brushes the ground early in the step (scuffing, switch bounce) must not end
// the step: the stance changes only after touchdown_min_phase of t_ssp.
TEST_F(WalkingControllerTest, EarlySwingContactDoesNotSwitchStance) {
  TouchDownAndWalk();
  ASSERT_EQ(State().stance, Side::kRight);
  const double t_min = params.touchdown.min_phase * params.hlip.t_ssp_s;
  while (State().phase_time_s < t_min - 2.0 * dt) {
    Tick(true, State().phase_time_s > 0.2 * t_min);  // left (swing) switch closed early on
    ASSERT_EQ(State().steps, 0) << "stance switched at phase " << State().phase_time_s;
    ASSERT_EQ(State().stance, Side::kRight);
  }
}

// Swing contact after touchdown_min_phase ends the step at once: the other foot is the stance
// foot. The old stance foot is still on its switch right after the switch; that must not flip
// the stance straight back (no chatter). (The height rule is lifted here: the commanded swing
// is still in the air at the min phase; ClosureInTheAirDoesNotEndTheStep tests it.)
TEST_F(WalkingControllerTest, SwingContactAfterMinPhaseSwitchesStanceOnce) {
  params.touchdown.switch_height_max_m = 1.0;
  Start();
  TouchDownAndWalk();
  const double t_walk = T();
  const double t_min = params.touchdown.min_phase * params.hlip.t_ssp_s;
  // Swing switch closed all the time from 0.8 t_min on: the switch happens at the first tick
  // at or past t_min.
  double last_phase = 0.0;
  while (State().steps == 0) {
    last_phase = State().phase_time_s;
    Tick(true, last_phase > 0.8 * t_min);
    ASSERT_LT(T() - t_walk, 1.0) << "never switched";
  }
  EXPECT_GE(last_phase + dt, t_min - 1e-9);
  EXPECT_LT(last_phase, t_min + 1e-9);
  EXPECT_EQ(State().stance, Side::kLeft);
  EXPECT_EQ(State().steps, 1);
  EXPECT_NEAR(State().phase_time_s, 0.0, 1e-12);
  // Double support for 0.1 s: both switches closed, no second switch.
  for (int i = 0; i < 100; ++i) {
    Tick(true, true);
    ASSERT_EQ(State().steps, 1) << "chattered at phase " << State().phase_time_s;
  }
  EXPECT_EQ(State().stance, Side::kLeft);
  // A switch that has not opened since lift-off ends no step (it may be stuck closed): the new
  // swing foot (right) lifts, its switch opens, and its closure after the min phase ends the
  // second step.
  last_phase = 0.0;
  while (State().steps == 1) {
    last_phase = State().phase_time_s;
    Tick(last_phase > 0.8 * t_min, true);
    ASSERT_LT(T(), 2.0) << "never switched";
  }
  EXPECT_GE(last_phase + dt, t_min - 1e-9);
  EXPECT_LT(last_phase, t_min + 1e-9);
  EXPECT_EQ(State().steps, 2);
  EXPECT_EQ(State().stance, Side::kRight);
}

// A switch that closes with its foot in the air (stuck closed, chatter) is no touchdown: the step
// ends when the measured foot has come down to switch_height_max_m, not at the min phase.
TEST_F(WalkingControllerTest, ClosureInTheAirDoesNotEndTheStep) {
  TouchDownAndWalk();
  const double t_min = params.touchdown.min_phase * params.hlip.t_ssp_s;
  double last_phase = 0.0, last_swing_z = 1.0;
  while (State().steps == 0) {
    last_phase = State().phase_time_s;
    last_swing_z = Telemetry().output_actual(kSwingZ);
    Tick(true, last_phase > 0.8 * t_min);
    ASSERT_LT(T(), 2.0) << "never switched";
  }
  EXPECT_GT(last_phase, t_min + 0.05) << "ended in the air";
  EXPECT_LE(last_swing_z, params.touchdown.switch_height_max_m + 0.005);
  EXPECT_LT(last_phase, params.hlip.t_ssp_s + dt);
}

// A foot on the ground whose switch stays open (stuck open): after the planned end the target
// keeps descending and the foot does not follow; blocked_margin_m below it, the step ends, long
// before the timeout.
TEST_F(WalkingControllerTest, FootHeldByTheGroundEndsTheStepWithoutItsSwitch) {
  TouchDownAndWalk();
  const double t_ssp = params.hlip.t_ssp_s;
  double last_phase = 0.0;
  while (State().steps == 0) {
    last_phase = State().phase_time_s;
    hold_joints = last_phase >= t_ssp - dt;  // the foot has reached the ground: it stays there
    Tick(true, false);
    ASSERT_LT(T(), 2.0) << "never switched";
  }
  const double expected = t_ssp + params.touchdown.blocked_margin_m / params.late_descent_mps;
  EXPECT_NEAR(last_phase, expected, 0.005);
  EXPECT_LT(last_phase, params.touchdown.timeout_phase * t_ssp - 0.05);
  EXPECT_EQ(State().stance, Side::kLeft);
}

// A swing foot that never reports contact and follows its target down (a broken switch over a
// hole): the stance switches anyway at step_timeout_phase of t_ssp, and only then.
TEST_F(WalkingControllerTest, NoSwingContactSwitchesAtTimeout) {
  TouchDownAndWalk();
  const double t_timeout = params.touchdown.timeout_phase * params.hlip.t_ssp_s;
  double last_phase = 0.0;
  while (State().steps == 0) {
    last_phase = State().phase_time_s;
    Tick(true, false);
    ASSERT_EQ(State().walk_state, WalkState::kWalking);
    ASSERT_LT(T(), 2.0) << "never switched";
  }
  EXPECT_GE(last_phase + dt, t_timeout - 1e-9);
  EXPECT_LT(last_phase, t_timeout + 1e-9);
  EXPECT_EQ(State().stance, Side::kLeft);
}

// Ten steps with touchdown at 0.9 t_ssp: stances alternate, every IK solve succeeds, nothing trips.
TEST_F(WalkingControllerTest, AlternatesStanceOverManySteps) {
  TouchDownAndWalk();
  const double t_ssp = params.hlip.t_ssp_s;
  for (int step = 0; step < 10; ++step) {
    const Side stance = State().stance;
    ASSERT_EQ(stance, step % 2 == 0 ? Side::kRight : Side::kLeft);
    while (State().steps == step) {
      const bool swing_down = State().phase_time_s >= 0.9 * t_ssp;
      const JointCommand cmd =
          Tick(stance == Side::kRight || swing_down, stance == Side::kLeft || swing_down);
      ASSERT_EQ(cmd.mode, JointMode::kActive) << "fault " << State().fault_flags;
      ASSERT_TRUE(Telemetry().values[kTelIkOk] == 1.0) << "IK failed at step " << step;
      for (int j = 0; j < kNumJoints; ++j) ASSERT_TRUE(std::isfinite(cmd.tau_ff_Nm[j]));
    }
  }
  EXPECT_EQ(State().steps, 10);
  EXPECT_EQ(State().walk_state, WalkState::kWalking);
  EXPECT_EQ(State().fault_flags, 0u);
}

// request_stop(): the controller does not start walking, it keeps standing in touchdown.
TEST_F(WalkingControllerTest, StopRequestedBeforeWalkingKeepsStanding) {
  controller->request_stop();
  Tick(true, true);
  for (int i = 0; i < static_cast<int>(2.0 * params.settle_s / dt); ++i) Tick(true, true);
  EXPECT_EQ(State().walk_state, WalkState::kTouchdown);
}

// --- parameters -------------------------------------------------------------------------------

class WalkingParamsTest : public ::testing::Test {
 protected:
  /// The ConfigError message of parse_walking_params, or "" if it did not throw.
  static std::string ParseError(const config::Config& cfg) {
    try {
      parse_walking_params(cfg.section(""));
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(WalkingParamsTest, ShippedFileParses) {
  const config::Config cfg = config::Config::load_file(kControllerYaml);
  const WalkingParams p = parse_walking_params(cfg.section(""));
  EXPECT_DOUBLE_EQ(p.hlip.z0_m, 0.34);
  EXPECT_DOUBLE_EQ(p.rate_hz, 1000.0);
  EXPECT_EQ(p.orbit, Orbit::kP1);
  EXPECT_NO_THROW(cfg.check_all_used());  // every key of the file is read by the parser
}

// Both integrators write the one speed correction: asking for both is refused, naming the keys.
TEST_F(WalkingParamsTest, StepAndVelocityIntegratorTogetherAreRefused) {
  config::Config cfg = config::Config::load_file(kControllerYaml);
  cfg.set("step_integrator.enabled", "true");
  EXPECT_EQ(ParseError(cfg), "");
  cfg.set("velocity_integrator.enabled", "true");
  const std::string msg = ParseError(cfg);
  EXPECT_THAT(msg, HasSubstr("step_integrator.enabled"));
  EXPECT_THAT(msg, HasSubstr("velocity_integrator.enabled"));
}

TEST_F(WalkingParamsTest, OutOfRangeOverrideNamesSourceKeyAndRange) {
  config::Config cfg = config::Config::load_file(kControllerYaml);
  cfg.set("hlip.z0_m", "5");
  const std::string msg = ParseError(cfg);
  EXPECT_THAT(msg, HasSubstr("--set"));
  EXPECT_THAT(msg, HasSubstr("hlip.z0_m"));
  EXPECT_THAT(msg, HasSubstr("[0.15, 0.6]"));
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
}

TEST_F(WalkingParamsTest, OutOfRangeValueInFileNamesThatFile) {
  // A copy of the shipped file with one value out of range, as a user's edit would make it.
  std::ifstream in(kControllerYaml);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string key = "touchdown_min_phase: 0.5";
  const auto at = yaml.find(key);
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, key.size(), "touchdown_min_phase: 1.5");
  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "walking_params_bad_range.yaml";
  std::ofstream(path) << yaml;

  const std::string msg = ParseError(config::Config::load_file(path));
  EXPECT_THAT(msg, HasSubstr(path.string()));
  EXPECT_THAT(msg, HasSubstr("gait.touchdown_min_phase"));
  EXPECT_THAT(msg, HasSubstr("[0, 1]"));
  std::filesystem::remove(path);
}

TEST_F(WalkingParamsTest, WrongTypeAndBadChoiceAreRejected) {
  config::Config cfg = config::Config::load_file(kControllerYaml);
  cfg.set("hlip.orbit", "p3");
  std::string msg = ParseError(cfg);
  EXPECT_THAT(msg, HasSubstr("hlip.orbit"));
  EXPECT_THAT(msg, HasSubstr("p1"));
  EXPECT_THAT(msg, HasSubstr("p2"));

  cfg = config::Config::load_file(kControllerYaml);
  cfg.set("safety.ik_failures_max", "many");
  msg = ParseError(cfg);
  EXPECT_THAT(msg, HasSubstr("safety.ik_failures_max"));
  EXPECT_THAT(msg, HasSubstr("integer"));
}

// The push-robustness keys (docs/controller.md): shipped values, ranges and cross-key checks.
TEST_F(WalkingParamsTest, PushRobustnessKeysAreParsedAndChecked) {
  config::Config cfg = config::Config::load_file(kControllerYaml);
  const WalkingParams p = parse_walking_params(cfg.section(""));
  EXPECT_TRUE(p.step_time_adaptation);
  EXPECT_DOUBLE_EQ(p.step_time_min_s, 0.18);
  EXPECT_DOUBLE_EQ(p.step_time_adapt_above_m, 0.2);
  EXPECT_DOUBLE_EQ(p.ik_fallback_error, 0.03);
  EXPECT_FALSE(p.estimator.estimate_disturbance);  // off as shipped, and only with adaptive

  cfg.set("gait.step_time_min_s", "0.35");  // in its range, but longer than t_ssp = 0.3
  EXPECT_THAT(ParseError(cfg), HasSubstr("gait.step_time_min_s"));
  cfg = config::Config::load_file(kControllerYaml);
  cfg.set("safety.ik_fallback_error", "0.5");
  EXPECT_THAT(ParseError(cfg), HasSubstr("safety.ik_fallback_error"));
  cfg = config::Config::load_file(kControllerYaml);
  cfg.set("adaptive.push_observer_phase", "[0.6, 0.2]");
  EXPECT_THAT(ParseError(cfg), HasSubstr("adaptive.push_observer_phase"));
  cfg = config::Config::load_file(kControllerYaml);
  cfg.set("adaptive.push_observer", "true");
  EXPECT_FALSE(parse_walking_params(cfg.section("")).estimator.estimate_disturbance);
  cfg.set("adaptive.enabled", "true");
  EXPECT_TRUE(parse_walking_params(cfg.section("")).estimator.estimate_disturbance);
}

TEST_F(WalkingParamsTest, CrossKeyChecksNameTheKey) {
  config::Config cfg = config::Config::load_file(kControllerYaml);
  cfg.set("safety.com_height_min_m", "0.4");  // in its own range, but above z0 = 0.34
  EXPECT_THAT(ParseError(cfg), HasSubstr("safety.com_height_min_m"));

  cfg = config::Config::load_file(kControllerYaml);
  cfg.set("adaptive.enabled", "true");
  cfg.set("hlip.orbit", "p2");
  EXPECT_THAT(ParseError(cfg), HasSubstr("adaptive.enabled"));
}

}  // namespace
}  // namespace stride::control
