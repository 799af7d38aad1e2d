// Whole simulated runs as `stride sim` makes them: the rigid_walk scenario loaded from its YAML,
// run in lockstep MuJoCo, and its run folder (summary.json, config.yaml, cycles.csv).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../support/exact_calibration.hpp"
#include "builtin/builtin.hpp"
#include "config/config.hpp"
#include "control/walker_telemetry.hpp"
#include "cycles_csv.hpp"
#include "model/rig_description.hpp"
#include "runtime/csv_log.hpp"
#include "runtime/scenario.hpp"
#include "sim/mujoco_backend.hpp"

namespace stride::runtime {
namespace {

using builtin::run_simulation;

namespace fs = std::filesystem;
using Sets = std::vector<std::pair<std::string, std::string>>;

const fs::path kRigidWalk = fs::path(STRIDE_CONFIG_DIR) / "scenarios" / "rigid_walk.yaml";

Scenario RigidWalk(double duration_s, Sets extra = {}) {
  Sets sets = {{"scenario.duration_s", std::to_string(duration_s)}};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_scenario(kRigidWalk, sets);
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, sep)) out.push_back(field);
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

/// A fresh, empty directory unique to the running test (ctest runs tests in parallel processes).
fs::path TestDir(const std::string& leaf) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(::testing::TempDir()) / "stride_runtime_test" /
                       (std::string(info->test_suite_name()) + "." + info->name()) / leaf;
  fs::remove_all(dir);
  return dir;
}

nlohmann::json ReadJson(const fs::path& path) {
  return nlohmann::json::parse(ReadFile(path), nullptr, /*allow_exceptions=*/false);
}

/// The summary without the two numbers that measure the host, not the run.
nlohmann::json WithoutTiming(nlohmann::json j) {
  j.erase("wall_time_s");
  j.erase("real_time_factor");
  return j;
}

/// The outputs the H-LIP walker tracks: its y_des_<name> / y_act_<name> telemetry pairs.
std::vector<std::string> TrackedOutputs() {
  std::vector<std::string> out;
  const auto& names = control::kWalkerTelemetryNames;
  for (std::string_view n : names) {
    if (!n.starts_with("y_des_")) continue;
    const std::string output(n.substr(6));
    if (std::find(names.begin(), names.end(), "y_act_" + output) != names.end()) {
      out.push_back(output);
    }
  }
  return out;
}

TEST(WalkerTelemetry, ComXIsNotATrackedOutput) {
  // The walkers hand the IK the measured COM x while walking: its error would be zero by
  // construction, so it is no y_des_/y_act_ pair and has no output_rms.
  EXPECT_THAT(TrackedOutputs(), ::testing::ElementsAre("com_z", "swing_x", "swing_z", "pitch"));
  EXPECT_THAT(control::kWalkerTelemetryNames, ::testing::Contains("com_x_target_m"));
  EXPECT_THAT(control::kWalkerTelemetryNames, ::testing::Contains("com_x_m"));
}

// The per-seed sensor biases switched off (docs/simulation.md, Fidelity).
const Sets& kNoSensorBiases = test::ExactCalibrationSets();

// speed_tolerance_mps: the plain H-LIP tracks to 1 cm/s with exact sensor calibration; seed 1's
// encoder zero offsets and IMU biases shift it by a few cm/s (docs/controller.md).
void ExpectWalked(const Summary& s, double v_des, double speed_tolerance_mps = 0.02) {
  EXPECT_EQ(s.outcome, Outcome::kWalked) << s.outcome_reason;
  EXPECT_FALSE(s.fell) << "fault_flags " << s.fault_flags;
  EXPECT_EQ(s.fault_flags, 0u);
  EXPECT_DOUBLE_EQ(s.velocity_desired_mps, v_des);
  EXPECT_LE(s.velocity_error_mps, speed_tolerance_mps) << "mean " << s.mean_velocity_mps;
  EXPECT_NEAR(s.mean_velocity_mps, v_des, speed_tolerance_mps);
  EXPECT_GE(s.ik_failures, 0) << "the H-LIP walker reports its IK";
  EXPECT_LE(s.ik_failures, 5);
  EXPECT_LT(s.ik_error_rms, 1e-4);
  EXPECT_LT(s.joint_error_rms_rad, 0.1);
  // One window for the energy family: the energy is the mean power times the window's time, and
  // the motors draw at least the positive work they deliver (cycles.csv checks the values).
  EXPECT_GT(s.power_mean_W, 0.0);
  EXPECT_NEAR(s.energy_window_J, s.power_mean_W * (s.last_half_end_s - s.last_half_start_s),
              1e-9 * s.energy_window_J);
  if (std::isfinite(s.cot)) EXPECT_GT(s.cot, s.cot_mechanical);
  const std::vector<std::string> tracked = TrackedOutputs();
  ASSERT_EQ(s.output_rms.size(), tracked.size());
  for (std::size_t i = 0; i < tracked.size(); ++i) {
    EXPECT_EQ(s.output_rms[i].first, tracked[i]);
    // Tracked, so not zero by construction: the swing foot lags its Bezier curve.
    EXPECT_GT(s.output_rms[i].second, 0.0) << tracked[i];
    EXPECT_TRUE(std::isfinite(s.output_rms[i].second)) << tracked[i];
  }
}

// (a) The walk of paper §V-A as shipped: 20 s on rigid ground at 0.2 m/s, the plain H-LIP (no
// integral action on the boom speed), every fidelity item on. Seed 1's sensor biases and encoder
// zero offsets make it walk 0.031 m/s fast (docs/controller.md): tracked to 4 cm/s.
TEST(ScenarioRunTest, RigidWalkWalksAtDesiredSpeed) {
  const Scenario scenario = RigidWalk(20.0);
  EXPECT_EQ(scenario.name, "rigid_walk");
  EXPECT_DOUBLE_EQ(scenario.duration_s, 20.0);
  const RunOutput out = run_simulation(scenario, "");
  const Summary& s = out.summary;
  ExpectWalked(s, 0.2, 0.04);
  EXPECT_GT(s.steps, 50);
  EXPECT_NEAR(s.duration_s, 20.0, 1e-6);
  EXPECT_EQ(out.loop.cycles, 20000);  // 20 s at 1 kHz, nothing cut short
  // 0.2 m/s at T = 0.3 s: 0.06 m per step, less what the rolling feet add (docs/controller.md).
  EXPECT_GT(s.step_length_mean_m, 0.02);
  EXPECT_LT(s.step_length_mean_m, 0.08);
  // The last half: from the first 10 ms sample at or after 10 s to the last cycle. The boom
  // covers the mean speed times that.
  EXPECT_GE(s.last_half_start_s, 10.0 - 1e-9);
  EXPECT_LT(s.last_half_start_s, 10.01);
  EXPECT_NEAR(s.last_half_end_s, 19.999, 1e-9);
  const double window_s = s.last_half_end_s - s.last_half_start_s;
  EXPECT_NEAR(s.distance_window_m, s.mean_velocity_mps * window_s, 1e-6);
  // COT: the window's energy over weight times the window's distance.
  EXPECT_NEAR(s.cot,
              s.energy_window_J /
                  (scenario.robot.total_mass_kg() * scenario.gravity_mps2 * s.distance_window_m),
              1e-12 * s.cot);
  EXPECT_EQ(static_cast<WalkState>(s.final_state), WalkState::kWalking);
  EXPECT_EQ(s.outcome_reason, "ran its 20.0 s; final state walking");
}

// The H-LIP's own tracking, its model and state estimate, apart from the calibration: with the
// per-seed sensor biases off (the other fidelity items on), 0.2 m/s to 1.5 cm/s in 20 s
// (measured 0.010; 60 s: 0.009, docs/controller.md).
TEST(ScenarioRunTest, WithExactCalibrationTracksToACentimetreAndAHalf) {
  Sets sets = kNoSensorBiases;
  const RunOutput out = run_simulation(RigidWalk(20.0, sets), "");
  ExpectWalked(out.summary, 0.2, 0.015);
}

// (b) The same controller stepping in place and walking faster. In place without the per-seed
// biases: with seed 1's it drifts at 0.06 m/s (docs/controller.md).
TEST(ScenarioRunTest, StepsInPlaceAtZeroSpeed) {
  Sets sets = kNoSensorBiases;
  sets.push_back({"controller.hlip.velocity_desired_mps", "0"});
  const RunOutput out = run_simulation(RigidWalk(12.0, sets), "");
  ExpectWalked(out.summary, 0.0);
  EXPECT_GT(out.summary.steps, 25);
  EXPECT_LT(std::abs(out.summary.step_length_mean_m), 0.02);
  EXPECT_EQ(static_cast<WalkState>(out.summary.final_state), WalkState::kWalking);
}

TEST(ScenarioRunTest, WalksAtPointThreeMetresPerSecond) {
  const RunOutput out =
      run_simulation(RigidWalk(12.0, {{"controller.hlip.velocity_desired_mps", "0.3"}}), "");
  ExpectWalked(out.summary, 0.3);
  EXPECT_GT(out.summary.steps, 25);
  EXPECT_GT(out.summary.step_length_mean_m, 0.04);
  EXPECT_TRUE(std::isfinite(out.summary.cot) && out.summary.cot > 0.0);
}

// P2 and LQR are options README advertises: both walk -0.3 ... 0.3 m/s, and the speed follows the
// command. The tolerance is the plain H-LIP's with seed 1's sensor biases (measured, 20 s: P2
// errors 0.004-0.061, LQR 0.002-0.063 m/s, all offset the same way as deadbeat P1).
TEST(ScenarioRunTest, P2AndLqrWalkFromMinusPointThreeToPointThree) {
  for (const char* option : {"controller.hlip.orbit=p2", "controller.hlip.gain=lqr"}) {
    const std::string key(option, std::strchr(option, '=') - option);
    const std::string value(std::strchr(option, '=') + 1);
    double last_speed = -1.0;
    for (const double v : {-0.3, -0.1, 0.0, 0.1, 0.2, 0.3}) {
      SCOPED_TRACE(std::string(option) + " at " + std::to_string(v));
      const Summary s =
          run_simulation(
              RigidWalk(12.0, {{key, value},
                               {"controller.hlip.velocity_desired_mps", std::to_string(v)}}),
              "")
              .summary;
      ExpectWalked(s, v, 0.08);
      EXPECT_GT(s.mean_velocity_mps, last_speed + 0.05) << "the speed follows the command";
      last_speed = s.mean_velocity_mps;
    }
  }
}

// P2 is not P1 at any speed: its left-stance steps are (1 + a) v T and its right-stance ones
// (1 - a) v T (a = hlip.p2_step_asymmetry, 0.3: a ratio of 1.86 in the H-LIP), so the commanded
// steps of the two stances differ in the ratio's direction at every nonzero speed, while P1's
// are equal. The walk's deadbeat corrections pull the ratio toward 1 (measured, 12 s, mean over
// the steps after 6 s: 1.38 / 1.34 / 1.46 / 1.75 at -0.2 / 0.1 / 0.2 / 0.3 m/s; P1 0.997-1.005).
// Exact joint sensing: seed 1's encoder zero errors alone make P1 limp (0.090 / 0.049 m steps).
TEST(ScenarioRunTest, P2StepsDifferByStanceAndP1StepsDoNot) {
  using testing_support::ReadCyclesCsv;
  for (const double v : {-0.2, 0.1, 0.3}) {
    for (const char* orbit : {"p1", "p2"}) {
      SCOPED_TRACE(std::string(orbit) + " at " + std::to_string(v));
      const fs::path dir = TestDir(std::string("orbit_") + orbit);
      const RunOutput out = run_simulation(
          RigidWalk(12.0, {{"controller.hlip.orbit", orbit},
                           {"controller.hlip.velocity_desired_mps", std::to_string(v)},
                           {"sim.sensors.ideal_joint_sensing", "true"}}),
          dir);
      ExpectWalked(out.summary, v, 0.05);
      const auto csv = ReadCyclesCsv(dir / "cycles.csv");
      // The step commanded at the last cycle of each stance, by stance, after the ramp.
      double sum[2] = {0.0, 0.0};
      int n[2] = {0, 0};
      for (std::size_t r = 0; r + 1 < csv.rows.size(); ++r) {
        if (csv.at(r + 1, "steps") > csv.at(r, "steps") && csv.at(r, "time_s") > 6.0) {
          const int stance = static_cast<int>(csv.at(r, "stance"));
          ASSERT_TRUE(stance == static_cast<int>(Side::kRight) ||
                      stance == static_cast<int>(Side::kLeft));
          sum[stance] += csv.at(r, "step_length_m");
          ++n[stance];
        }
      }
      ASSERT_GE(n[0], 5);
      ASSERT_GE(n[1], 5);
      const double left = sum[static_cast<int>(Side::kLeft)] / n[static_cast<int>(Side::kLeft)];
      const double right = sum[static_cast<int>(Side::kRight)] / n[static_cast<int>(Side::kRight)];
      const double ratio = left / right;
      if (std::string(orbit) == "p2") {
        EXPECT_GT(ratio, 1.25) << "left " << left << " m, right " << right << " m";
        EXPECT_LT(ratio, 1.0 + 2.0 * 0.3 / (1.0 - 0.3) + 0.1) << "beyond the H-LIP's own ratio";
      } else {
        EXPECT_NEAR(ratio, 1.0, 0.05) << "left " << left << " m, right " << right << " m";
      }
    }
  }
}

// The step integrator (controller.step_integrator) holds the mean commanded step of the nominal
// steps at v T, which the adaptive S2S's feedback settles short of: at 0.3 m/s, seed 1, 30 s, the
// commanded steps after 15 s average 0.077 m without it (0.09 asked) and the robot walks 0.253
// m/s; with it 0.301 m/s (measured). The step lengths come from cycles.csv, the speed from the
// boom's true motion, neither from the integrator.
TEST(ScenarioRunTest, StepIntegratorHoldsTheCommandedStepAtVT) {
  using testing_support::ReadCyclesCsv;
  const double v = 0.3;
  double error_without = 0.0;
  for (const bool on : {false, true}) {
    SCOPED_TRACE(on ? "with the step integrator" : "without");
    const fs::path dir = TestDir(on ? "step_integrator_on" : "step_integrator_off");
    const RunOutput out = run_simulation(
        RigidWalk(30.0, {{"controller.adaptive.enabled", "true"},
                         {"controller.hlip.velocity_desired_mps", std::to_string(v)},
                         {"controller.step_integrator.enabled", on ? "true" : "false"}}),
        dir);
    const auto csv = ReadCyclesCsv(dir / "cycles.csv");
    double sum = 0.0;
    int n = 0;
    for (std::size_t r = 0; r + 1 < csv.rows.size(); ++r) {
      if (csv.at(r + 1, "steps") > csv.at(r, "steps") && csv.at(r, "time_s") > 15.0) {
        sum += csv.at(r, "step_length_m");
        ++n;
      }
    }
    ASSERT_GE(n, 40);
    const double vt = v * 0.3;  // hlip.t_ssp_s 0.3 s, no double support
    if (on) {
      EXPECT_NEAR(sum / n, vt, 0.03 * vt);
      EXPECT_EQ(out.summary.outcome, Outcome::kWalked) << out.summary.outcome_reason;
      EXPECT_LE(out.summary.velocity_error_mps, 0.01) << "mean " << out.summary.mean_velocity_mps;
      EXPECT_LT(out.summary.velocity_error_mps, 0.5 * error_without);
    } else {
      EXPECT_LT(sum / n, 0.95 * vt) << "the settled-short steps this option is for";
      error_without = out.summary.velocity_error_mps;
    }
  }
}

// A robot that cannot stand (no joint stiffness, no feed-forward) is reported as fallen, with the
// reason, and the run ends shortly (LoopOptions::after_fall_s) after the fall.
TEST(ScenarioRunTest, CollapseIsReportedAsFall) {
  const RunOutput out =
      run_simulation(RigidWalk(10.0, {{"controller.joint_pd.kp_hip_Nm_per_rad", "0"},
                                      {"controller.joint_pd.kp_knee_Nm_per_rad", "0"},
                                      {"controller.joint_pd.gravity_compensation", "false"}}),
                     "");
  EXPECT_EQ(out.summary.outcome, Outcome::kFell);
  EXPECT_TRUE(out.summary.fell);
  EXPECT_THAT(out.summary.outcome_reason, ::testing::StartsWith("the controller fell at t = "));
  EXPECT_EQ(static_cast<WalkState>(out.summary.final_state), WalkState::kFallen);
  EXPECT_NE(out.summary.fault_flags, 0u);
  EXPECT_LT(out.loop.cycles, 9000) << "the run did not end after the fall";
  EXPECT_NEAR(out.summary.duration_s, static_cast<double>(out.loop.cycles) / 1000.0, 1e-9);
}

// (c) A run is a pure function of its configuration and seed.
TEST(ScenarioRunTest, SameSeedGivesByteIdenticalRun) {
  const Scenario scenario = RigidWalk(6.0);
  const fs::path a = TestDir("a"), b = TestDir("b");
  const RunOutput ra = run_simulation(scenario, a);
  const RunOutput rb = run_simulation(scenario, b);
  EXPECT_EQ(ra.loop.cycles, rb.loop.cycles);
  const std::string csv_a = ReadFile(a / "cycles.csv");
  ASSERT_GT(csv_a.size(), 100000u);
  EXPECT_TRUE(csv_a == ReadFile(b / "cycles.csv")) << "cycles.csv differs between two runs";
  const nlohmann::json ja = ReadJson(a / "summary.json"), jb = ReadJson(b / "summary.json");
  ASSERT_TRUE(ja.is_object());
  EXPECT_EQ(WithoutTiming(ja), WithoutTiming(jb));
  EXPECT_EQ(ReadFile(a / "config.yaml"), ReadFile(b / "config.yaml"));
}

TEST(ScenarioRunTest, DifferentSeedGivesDifferentRun) {
  const fs::path a = TestDir("seed1"), b = TestDir("seed2");
  run_simulation(RigidWalk(3.0, {{"scenario.seed", "1"}}), a);
  run_simulation(RigidWalk(3.0, {{"scenario.seed", "2"}}), b);
  const std::string csv_a = ReadFile(a / "cycles.csv");
  const std::string csv_b = ReadFile(b / "cycles.csv");
  EXPECT_EQ(Split(csv_a, '\n').size(), Split(csv_b, '\n').size());
  EXPECT_FALSE(csv_a == csv_b) << "the seed does not reach the sensor noise";
  EXPECT_NE(ReadJson(a / "summary.json")["seed"], ReadJson(b / "summary.json")["seed"]);
}

// (d) The run folder's config.yaml is enough to rerun: reloaded, it reproduces the same log.
TEST(ScenarioRunTest, RunFolderConfigReproducesTheRun) {
  // Overrides (as --set would give) must be in config.yaml too, not only the files' values.
  const Scenario scenario =
      RigidWalk(6.0, {{"scenario.seed", "7"}, {"controller.hlip.velocity_desired_mps", "0.15"}});
  const fs::path first = TestDir("first"), again = TestDir("again");
  const RunOutput r1 = run_simulation(scenario, first);

  const Scenario reloaded = scenario_from_config(config::Config::load_file(first / "config.yaml"));
  EXPECT_EQ(reloaded.name, scenario.name);
  EXPECT_EQ(reloaded.seed, 7u);
  EXPECT_DOUBLE_EQ(reloaded.duration_s, 6.0);
  EXPECT_DOUBLE_EQ(
      reloaded.config.section("controller.hlip").number("velocity_desired_mps", -1.0, 1.0), 0.15);
  const RunOutput r2 = run_simulation(reloaded, again);
  EXPECT_EQ(r1.loop.cycles, r2.loop.cycles);
  EXPECT_TRUE(ReadFile(first / "cycles.csv") == ReadFile(again / "cycles.csv"))
      << "rerun from config.yaml differs";
  EXPECT_EQ(WithoutTiming(ReadJson(first / "summary.json")),
            WithoutTiming(ReadJson(again / "summary.json")));
  // And it resolves to itself: config.yaml of the rerun is the same file.
  EXPECT_EQ(ReadFile(first / "config.yaml"), ReadFile(again / "config.yaml"));
}

class RunFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = TestDir("run");
    out = run_simulation(RigidWalk(4.0), dir);
  }
  fs::path dir;
  RunOutput out;
};

// (e) summary.json carries every metric the issue asks for, with the right types.
TEST_F(RunFolderTest, SummaryJsonHasEveryRequiredKey) {
  const nlohmann::json j = ReadJson(dir / "summary.json");
  ASSERT_TRUE(j.is_object()) << "summary.json does not parse";
  EXPECT_EQ(j["outcome"], "walked");
  EXPECT_EQ(j["outcome_reason"], "ran its 4.0 s; final state walking");
  ASSERT_TRUE(j.contains("fell"));
  EXPECT_TRUE(j["fell"].is_boolean());
  EXPECT_FALSE(j["fell"].get<bool>());
  ASSERT_TRUE(j.contains("windows"));
  EXPECT_EQ(j["windows"]["speed"], "last half of the run");
  EXPECT_EQ(j["windows"]["energy"], "last half of the run");
  ASSERT_TRUE(j.contains("steps"));
  EXPECT_TRUE(j["steps"].is_number_integer());
  EXPECT_EQ(j["steps"].get<int>(), out.summary.steps);
  for (const char* key :
       {"duration_s", "mean_velocity_mps", "velocity_error_mps", "step_velocity_error_mps",
        "step_length_mean_m", "ik_error_rms", "joint_error_rms_rad", "energy_window_J",
        "distance_window_m", "power_mean_W", "cot", "cot_mechanical", "com_velocity_mean_mps",
        "stance_slip_rms_mps", "peak_torque_Nm", "wall_time_s", "real_time_factor"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_TRUE(j[key].is_number()) << key << " = " << j[key].dump();
  }
  ASSERT_TRUE(j.contains("output_rms"));
  ASSERT_TRUE(j["output_rms"].is_object());
  for (const char* key : {"com_z", "swing_x", "swing_z", "pitch"}) {
    ASSERT_TRUE(j["output_rms"].contains(key)) << "output_rms." << key;
    EXPECT_TRUE(j["output_rms"][key].is_number()) << "output_rms." << key;
  }
  EXPECT_FALSE(j["output_rms"].contains("com_x")) << "not tracked: no error to report";
  // Simulation measures everything: no estimates.
  for (const char* key : {"energy_window_J_estimated", "power_mean_W_estimated", "cot_estimated"}) {
    EXPECT_FALSE(j.contains(key)) << key;
  }
  EXPECT_NEAR(j["duration_s"].get<double>(), 4.0, 1e-6);
  EXPECT_GT(j["real_time_factor"].get<double>(), 0.0);
  EXPECT_EQ(j["scenario"], "rigid_walk");
}

/// Agreement of a summary value with the same number recomputed from cycles.csv (9 significant
/// digits per value).
void ExpectSame(double summary, double from_csv, const std::string& what) {
  EXPECT_NEAR(summary, from_csv, 1e-9 + 1e-6 * std::abs(from_csv))
      << what << ": summary.json " << summary << ", from cycles.csv " << from_csv;
}

// (e') Every number of summary.json, recomputed from cycles.csv by its definition over the window
// summary.json states (docs/metrics.md): the metrics hold to what the logger wrote.
TEST_F(RunFolderTest, SummaryAgreesWithItsCyclesCsv) {
  using namespace testing_support;
  const nlohmann::json j = ReadJson(dir / "summary.json");
  const CyclesCsv c = ReadCyclesCsv(dir / "cycles.csv");
  ASSERT_EQ(static_cast<long>(c.rows.size()), out.loop.cycles);
  const Scenario scenario = RigidWalk(4.0);
  const double dt = 1.0 / scenario.control_rate_hz;
  const CycleWindow w = LastHalf(j);
  EXPECT_GE(w.start_s, 2.0 - 1e-9);
  EXPECT_LT(w.start_s, 2.01);
  EXPECT_NEAR(w.end_s, c.at(c.rows.size() - 1, "time_s"), 1e-6);

  // Speed and steps, last half.
  const double x0 = c.at(RowAt(c, w.start_s), "base_x_m"), x1 = c.at(RowAt(c, w.end_s), "base_x_m");
  ExpectSame(j["mean_velocity_mps"], (x1 - x0) / w.length_s(), "mean_velocity_mps");
  ExpectSame(j["velocity_error_mps"], std::abs((x1 - x0) / w.length_s() - 0.2),
             "velocity_error_mps");
  ExpectSame(j["distance_window_m"], std::abs(x1 - x0), "distance_window_m");
  const std::vector<Touchdown> steps = Touchdowns(c);
  EXPECT_EQ(static_cast<int>(steps.size()), j["steps"].get<int>());
  const auto in_window = [&](double t) { return w.contains(t); };
  ExpectSame(j["step_velocity_error_mps"], MeanStepSpeedError(steps, in_window, 0.2),
             "step_velocity_error_mps");
  ExpectSame(j["step_length_mean_m"], MeanStepLength(steps, in_window), "step_length_mean_m");

  // Energy, last half: power from V I, COT from it with the robot's mass and the world's g.
  const double energy_J =
      SumOver(c, w, [&](std::size_t r) { return ElectricalPower_W(c, r); }) * dt;
  const double work_J = SumOver(c, w, [&](std::size_t r) { return MechanicalPower_W(c, r); }) * dt;
  const double weight_N = scenario.robot.total_mass_kg() * scenario.gravity_mps2;
  ExpectSame(j["energy_window_J"], energy_J, "energy_window_J");
  ExpectSame(j["power_mean_W"], energy_J / w.length_s(), "power_mean_W");
  ExpectSame(j["cot"], energy_J / (weight_N * std::abs(x1 - x0)), "cot");
  ExpectSame(j["cot_mechanical"], work_J / (weight_N * std::abs(x1 - x0)), "cot_mechanical");
  EXPECT_GT(energy_J, work_J) << "the motors deliver less than they draw";
  const double n = SumOver(c, w, [](std::size_t) { return 1.0; });
  ExpectSame(j["com_velocity_mean_mps"],
             SumOver(c, w, [&](std::size_t r) { return c.at(r, "com_xd_mps"); }) / n,
             "com_velocity_mean_mps");

  // Tracking, walking cycles of the whole run.
  const CycleWindow whole{-1.0, w.end_s};
  const auto walking = [&](std::size_t r) {
    return c.at(r, "state") == static_cast<double>(WalkState::kWalking);
  };
  const double n_walk = SumOver(c, whole, [&](std::size_t r) { return walking(r); });
  ASSERT_GT(n_walk, 1000.0);
  for (const std::string& o : TrackedOutputs()) {
    const double sq = SumOver(c, whole, [&](std::size_t r) {
      const double e = c.at(r, "y_des_" + o) - c.at(r, "y_act_" + o);
      return walking(r) ? e * e : 0.0;
    });
    ExpectSame(j["output_rms"][o], std::sqrt(sq / n_walk), "output_rms." + o);
  }
  const double joint_sq = SumOver(c, whole, [&](std::size_t r) {
    double sum = 0.0;
    for (std::string_view jn : kJointNames) {
      const std::string name(jn);
      const double e = c.at(r, "q_des_" + name + "_rad") - c.at(r, "q_" + name + "_rad");
      sum += e * e;
    }
    return walking(r) ? sum / kNumJoints : 0.0;
  });
  ExpectSame(j["joint_error_rms_rad"], std::sqrt(joint_sq / n_walk), "joint_error_rms_rad");

  // Actuation, the whole run.
  double peak_Nm = 0.0;
  double saturated = 0.0;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    bool at_limit = false;
    for (std::string_view jn : kJointNames) {
      const std::string name(jn);
      peak_Nm = std::max(peak_Nm, std::abs(c.at(r, "torque_" + name + "_Nm")));
      at_limit |= std::abs(c.at(r, "voltage_" + name + "_V")) >=
                  0.999 * scenario.robot.motor.voltage_limit_V;
    }
    saturated += at_limit;
  }
  ExpectSame(j["peak_torque_Nm"], peak_Nm, "peak_torque_Nm");
  ExpectSame(j["voltage_saturation_fraction"], saturated / static_cast<double>(c.rows.size()),
             "voltage_saturation_fraction");
}

// A typo anywhere in the tree -- in the controller's section, the simulation's, or one the run
// does not use -- is rejected before the run, naming the key.
TEST(ScenarioLoadTest, UnknownKeysAnywhereAreRejectedBeforeARun) {
  const registry::Registry registry = builtin::make_registry();
  const std::vector<std::pair<std::string, std::string>> typos = {
      {"controller.hlip.z0_mm", "controller:\n  hlip:\n    z0_mm: 1\n"},
      {"sim.motors.servo_rate", "sim:\n  motors:\n    servo_rate: 1\n"},
      {"world.gravity", "world:\n  gravity: 1\n"}};
  for (const auto& [key, yaml] : typos) {
    const config::Config tree = config::Config::from_string(
        "include: " + kRigidWalk.string() + "\n" + yaml, "typo.yaml", kRigidWalk.parent_path());
    try {
      builtin::validate(registry, scenario_from_config(tree));
      FAIL() << key << ": no error";
    } catch (const config::ConfigError& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr(key)) << e.what();
    }
  }
}

// (f) cycles.csv: the documented header, one row per control cycle, every row complete.
TEST_F(RunFolderTest, CsvHasDocumentedColumnsAndOneRowPerCycle) {
  const std::vector<std::string> lines = Split(ReadFile(dir / "cycles.csv"), '\n');
  ASSERT_GE(lines.size(), 2u);
  EXPECT_EQ(lines.back(), "") << "file must end with a newline";
  const std::vector<std::string> rows(lines.begin() + 1, lines.end() - 1);
  EXPECT_EQ(static_cast<long>(rows.size()), out.loop.cycles);
  EXPECT_EQ(out.loop.cycles, 4000);

  EXPECT_EQ(lines[0], CsvLog::header({control::kWalkerTelemetryNames, sim::kSimTelemetryNames}));
  const std::vector<std::string> cols = Split(lines[0], ',');
  std::vector<std::string> expected = {"time_s",        "state",     "stance",     "steps",
                                       "phase_s",       "v_des_mps", "hlip_p_m",   "hlip_v_mps",
                                       "step_length_m", "ik_error",  "pitch_rad",  "contact_right",
                                       "contact_left",  "base_x_m",  "fault_flags"};
  for (const std::string& o : TrackedOutputs()) {
    expected.push_back("y_des_" + o);
    expected.push_back("y_act_" + o);
  }
  expected.push_back("com_x_target_m");
  expected.push_back("com_x_m");
  for (auto jn : kJointNames) {
    const std::string j(jn);
    for (const std::string& c :
         {"q_des_" + j + "_rad", "q_" + j + "_rad", "qd_" + j + "_radps", "tau_ff_" + j + "_Nm",
          "torque_" + j + "_Nm", "voltage_" + j + "_V", "current_" + j + "_A"}) {
      expected.push_back(c);
    }
  }
  for (const std::string& c : expected) EXPECT_THAT(cols, ::testing::Contains(c));
  std::set<std::string> unique(cols.begin(), cols.end());
  EXPECT_EQ(unique.size(), cols.size()) << "duplicate column names";

  // Every row has every column; time advances by one control period; the state machine goes
  // hold -> touchdown -> walking; the steps column ends at the summary's count.
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
  };
  double t_prev = -1.0;
  int max_state = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::vector<std::string> f = Split(rows[i], ',');
    ASSERT_EQ(f.size(), cols.size()) << "row " << i;
    const double t = std::stod(f[col("time_s")]);
    if (i > 0) {
      ASSERT_NEAR(t - t_prev, 0.001, 1e-6) << "row " << i;
    }
    t_prev = t;
    const int state = std::stoi(f[col("state")]);
    ASSERT_GE(state, max_state) << "state went back at row " << i;
    max_state = state;
  }
  EXPECT_EQ(max_state, static_cast<int>(WalkState::kWalking));
  EXPECT_EQ(std::stoi(Split(rows.back(), ',')[col("steps")]), out.summary.steps);
  EXPECT_TRUE(fs::exists(dir / "config.yaml"));
}

// A bad override fails validation, before any simulation, naming the key.
TEST(ScenarioLoadTest, BadOverrideIsRejectedWithKey) {
  try {
    builtin::validate(builtin::make_registry(), RigidWalk(1.0, {{"controller.hlip.z0_m", "5"}}));
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("controller.hlip.z0_m"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("[0.15, 0.6]"));
  }
}

// The rig is a default section like the world: a scenario that names neither walks in the
// shipped ones, with the rig the propeller node drives (config/rig/default.yaml).
TEST(ScenarioLoadTest, ScenarioWithoutRigGetsTheShippedOne) {
  const fs::path dir(STRIDE_CONFIG_DIR);
  const auto include = [&](const char* key, const fs::path& file) {
    return std::string(key) + ": {include: " + (dir / file).string() + "}\n";
  };
  const Scenario s = scenario_from_config(config::Config::from_string(
      "scenario: {name: no_rig, duration_s: 1, seed: 1}\n" + include("robot", "robot/stride.yaml") +
          include("controller", "controller/hlip_walk.yaml") + include("sim", "sim/default.yaml"),
      "no_rig.yaml"));
  EXPECT_THAT(s.config.source_of("rig.thrust_curve.1.thrust_gf"),
              ::testing::HasSubstr("rig/default.yaml"));
  EXPECT_NO_THROW(builtin::validate(builtin::make_registry(), s));
}

sim::SimParams SimOf(const Scenario& s) {
  return sim::parse_sim_params(s.config.section("sim"),
                               model::parse_rig_description(s.config.section("rig")),
                               1.0 / s.control_rate_hz, s.gravity_mps2);
}

TEST(ScenarioLoadTest, ServoRateMustDivideThePhysicsRate) {
  EXPECT_EQ(SimOf(RigidWalk(1.0)).servo_period_steps, 2);  // 1 kHz, the firmware's rate
  EXPECT_EQ(SimOf(RigidWalk(1.0, {{"sim.motors.servo_rate_hz", "250"}})).servo_period_steps, 8);
  try {
    SimOf(RigidWalk(1.0, {{"sim.motors.servo_rate_hz", "300"}}));
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("servo_rate_hz"));
  }
}

// The servo's rate is physics, not bookkeeping: a servo that samples and holds at 250 Hz (the
// Mega's loop with the float servo) tracks the gait's joint trajectories visibly worse than the
// 1 kHz integer servo, and the walk no longer reaches its speed (docs/firmware.md has the table).
TEST(ScenarioRunTest, SlowServoTracksWorse) {
  const Summary fast = run_simulation(RigidWalk(6.0), "").summary;
  const Summary slow =
      run_simulation(RigidWalk(6.0, {{"sim.motors.servo_rate_hz", "250"},
                                     {"sim.sensors.encoder_velocity_window_samples", "5"}}),
                     "")
          .summary;
  // Measured (seed 1, 6 s): 0.0379 vs 0.0306 rad.
  EXPECT_GT(slow.joint_error_rms_rad, 1.15 * fast.joint_error_rms_rad);
}

// Pushes while walking (docs/disturbances.md, "Surviving pushes"): the adaptive H-LIP walks on
// through 5 N held and 1 s pushes, fore and aft, each started at two gait phases (7.05 s: early
// in a step, where the shipped controller before the step-time adaptation fell in 7 of 8 of
// these runs; 7.2 s: late in it). Seeds 1 and 2, 12 s of which 5 under the push.
struct PushCase {
  const char* name;
  double magnitude_N;  ///< negative: aft (the propeller mounted the other way round)
  double duration_s;   ///< 0: held to the end
  int seed;
};
class PushRecovery : public ::testing::TestWithParam<PushCase> {};

TEST_P(PushRecovery, AdaptiveHlipWalksOn) {
  const PushCase& c = GetParam();
  for (const double start_s : {7.05, 7.2}) {
    std::string push =
        "[{propeller: horizontal, type: " + std::string(c.duration_s > 0.0 ? "pulse" : "step") +
        ", start_s: " + std::to_string(start_s) + ", magnitude_N: " + std::to_string(c.magnitude_N);
    if (c.duration_s > 0.0) push += ", duration_s: " + std::to_string(c.duration_s);
    push += "}]";
    const Sets sets = {{"scenario.seed", std::to_string(c.seed)},
                       {"controller.adaptive.enabled", "true"},
                       {"rig.horizontal.direction", c.magnitude_N < 0.0 ? "-1" : "1"},
                       {"sim.disturbances", push}};
    const RunOutput out = run_simulation(RigidWalk(12.0, sets), "");
    EXPECT_EQ(out.summary.outcome, Outcome::kWalked)
        << c.name << " from " << start_s << " s: " << out.summary.outcome_reason;
    EXPECT_EQ(out.summary.fault_flags, 0u) << c.name << " from " << start_s << " s";
  }
}

INSTANTIATE_TEST_SUITE_P(FiveNewtons, PushRecovery,
                         ::testing::Values(PushCase{"held_fore_seed1", 5.0, 0.0, 1},
                                           PushCase{"held_fore_seed2", 5.0, 0.0, 2},
                                           PushCase{"held_aft_seed1", -5.0, 0.0, 1},
                                           PushCase{"held_aft_seed2", -5.0, 0.0, 2},
                                           PushCase{"pulse_fore_seed1", 5.0, 1.0, 1},
                                           PushCase{"pulse_fore_seed2", 5.0, 1.0, 2},
                                           PushCase{"pulse_aft_seed1", -5.0, 1.0, 1},
                                           PushCase{"pulse_aft_seed2", -5.0, 1.0, 2}),
                         [](const ::testing::TestParamInfo<PushCase>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
}  // namespace stride::runtime
