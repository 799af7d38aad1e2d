// The benchmark's pieces without running a simulation: the file's validation, how conditions and
// trials expand (the overrides each trial runs, the draws shared by every controller), how a
// trial is judged from its summary, the Wilson interval, and the scorecard's headline numbers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "config/config.hpp"
#include "evaluate/benchmark.hpp"
#include "evaluate/scorecard.hpp"

namespace stride::evaluate {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using ::testing::HasSubstr;

fs::path WriteBenchmark(const std::string& name, const std::string& body) {
  const fs::path dir = fs::path(::testing::TempDir()) / "stride_evaluate_test";
  fs::create_directories(dir);
  const fs::path file = dir / (name + ".yaml");
  std::ofstream(file) << body;
  return file;
}

const char* kControllers =
    "  controllers:\n"
    "    - {name: fixed, scenario: rigid_walk}\n"
    "    - {name: adaptive, scenario: rigid_walk, set: {controller.adaptive.enabled: true}}\n";

std::string Bench(const std::string& batteries, const std::string& head = "  trials: 3\n") {
  return std::string("benchmark:\n  name: t\n") + head + "  seed_base: 7\n" + kControllers +
         batteries;
}

const char* kPush =
    "  push:\n"
    "    duration_s: 12\n"
    "    speed_mps: 0.2\n"
    "    start_s: 5\n"
    "    phase_window_s: 0.6\n"
    "    directions: [fore, aft]\n"
    "    durations_s: [0.5, held]\n"
    "    forces_N: [3, 5]\n"
    "    quick: {directions: [aft], forces_N: [5]}\n";

std::string OverrideValue(const sweep::Cell& cell, const std::string& key) {
  std::string value;
  for (const auto& o : cell.overrides) {
    if (o.key == key) value = o.value;  // the last one wins, as in load_scenario
  }
  return value;
}

TEST(WilsonInterval, MatchesTheClosedForm) {
  // Reference values of the Wilson score interval at z = 1.96.
  const Interval none = wilson_interval(0, 10);
  EXPECT_DOUBLE_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.2775, 1e-4);
  const Interval half = wilson_interval(5, 10);
  EXPECT_NEAR(half.low, 0.2366, 1e-4);
  EXPECT_NEAR(half.high, 0.7634, 1e-4);
  const Interval all40 = wilson_interval(40, 40);
  EXPECT_NEAR(all40.low, 0.9124, 1e-4);
  EXPECT_DOUBLE_EQ(all40.high, 1.0);
  const Interval nothing = wilson_interval(0, 0);
  EXPECT_DOUBLE_EQ(nothing.low, 0.0);
  EXPECT_DOUBLE_EQ(nothing.high, 1.0);
}

TEST(Judge, WalkedWithinTheSpeedBoundSucceedsAndEveryOtherOutcomeFails) {
  Condition speed;
  speed.success.max_velocity_error_mps = 0.05;
  EXPECT_TRUE(judge(speed, {{"outcome", "walked"}, {"velocity_error_mps", 0.01}}).success);
  const TrialVerdict slow = judge(speed, {{"outcome", "walked"}, {"velocity_error_mps", 0.2}});
  EXPECT_FALSE(slow.success);
  EXPECT_THAT(slow.why, HasSubstr("speed error above 0.050"));
  // Not measured is not a pass.
  EXPECT_FALSE(judge(speed, {{"outcome", "walked"}, {"velocity_error_mps", nullptr}}).success);
  const TrialVerdict fell = judge(speed, {{"outcome", "fell"}, {"velocity_error_mps", 0.0}});
  EXPECT_FALSE(fell.success);
  EXPECT_EQ(fell.why, "fell");
  EXPECT_FALSE(judge(speed, {{"outcome", "fault"}, {"velocity_error_mps", 0.0}}).success);

  Condition fault;
  fault.success.must_walk = false;
  fault.success.fault_handled = true;
  EXPECT_TRUE(
      judge(fault, {{"outcome", "fault"}, {"faults", {{"handled", "safe_state"}}}}).success);
  EXPECT_TRUE(
      judge(fault, {{"outcome", "walked"}, {"faults", {{"handled", "recovered"}}}}).success);
  EXPECT_FALSE(
      judge(fault, {{"outcome", "walked"}, {"faults", {{"handled", "unhandled"}}}}).success);
  // A summary that does not say how the fault went is not a handled fault.
  EXPECT_FALSE(judge(fault, {{"outcome", "walked"}}).success);
  const TrialVerdict unfair =
      judge(fault, {{"outcome", "fell"}, {"faults", {{"handled", nullptr}}}});
  EXPECT_FALSE(unfair.success);
  EXPECT_EQ(unfair.why, "fault not judged (null)");
}

TEST(LoadBenchmark, PushGridIsDirectionsTimesDurationsTimesForcesWithReversedMounts) {
  const Spec spec = load_benchmark(WriteBenchmark("push", Bench(kPush)));
  ASSERT_EQ(spec.conditions.size(), 8u);
  ASSERT_EQ(spec.controllers.size(), 2u);
  EXPECT_EQ(spec.trials, 3);
  const Condition& first = spec.conditions[0];
  EXPECT_EQ(first.id, "push_0.5s_fore_3N");
  EXPECT_DOUBLE_EQ(first.numbers.at("impulse_Ns"), 1.5);
  EXPECT_EQ(push_disturbance(first, 5.25),
            "[{propeller: horizontal, type: pulse, start_s: 5.25, magnitude_N: 3, duration_s: "
            "0.5}]");
  const Condition& aft_held = spec.conditions[7];
  EXPECT_EQ(aft_held.id, "push_held_aft_5N");
  EXPECT_FALSE(aft_held.numbers.count("duration_s"));
  EXPECT_EQ(push_disturbance(aft_held, 5.0),
            "[{propeller: horizontal, type: step, start_s: 5, magnitude_N: -5}]");
  EXPECT_EQ(aft_held.overrides.at(0).key, "rig.horizontal.direction");
  EXPECT_EQ(aft_held.overrides.at(0).value, "-1");
}

TEST(LoadBenchmark, QuickReplacesTheListedKeysAndTrials) {
  LoadOptions quick;
  quick.quick = true;
  const Spec spec = load_benchmark(
      WriteBenchmark("quick", Bench(kPush, "  trials: 3\n  quick: {trials: 1}\n")), quick);
  EXPECT_EQ(spec.trials, 1);
  ASSERT_EQ(spec.conditions.size(), 2u);  // aft x {0.5, held} x 5 N
  EXPECT_EQ(spec.conditions[0].id, "push_0.5s_aft_5N");
  LoadOptions more;
  more.trials = 5;
  more.controllers = {"adaptive"};
  const Spec picked = load_benchmark(WriteBenchmark("quick2", Bench(kPush)), more);
  EXPECT_EQ(picked.trials, 5);
  ASSERT_EQ(picked.controllers.size(), 1u);
  EXPECT_EQ(picked.controllers[0].name, "adaptive");
}

TEST(LoadBenchmark, TheShippedPolicyBenchmarkGivesTheDeployedPolicyTheHlipSpeedKey) {
  // hlip_policy reads the H-LIP's keys: a scenario added by name gets controller.hlip's speed.
  const Spec spec = load_benchmark(STRIDE_CONFIG_DIR "/benchmarks/policy.yaml");
  ASSERT_EQ(spec.controllers.size(), 3u);
  EXPECT_EQ(spec.controllers[2].name, "residual_policy");
  EXPECT_EQ(spec.controllers[2].speed_key, "controller.hlip.velocity_desired_mps");
  LoadOptions added;
  added.controllers = {"policy_walk"};
  const Spec picked = load_benchmark(STRIDE_CONFIG_DIR "/benchmarks/policy.yaml", added);
  ASSERT_EQ(picked.controllers.size(), 1u);
  EXPECT_EQ(picked.controllers[0].speed_key, "controller.hlip.velocity_desired_mps");
}

TEST(LoadBenchmark, BadFilesNameTheKey) {
  auto error = [](const std::string& name, const std::string& body, LoadOptions o = {}) {
    try {
      load_benchmark(WriteBenchmark(name, body), o);
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("typo", Bench("  speed:\n    duration_s: 5\n    speeds_mps: [0.1]\n"
                                  "    max_velocity_error_mps: 0.05\n    spedes: 1\n")),
              HasSubstr("benchmark.speed.spedes: unknown key"));
  EXPECT_THAT(error("dir", Bench(std::string(kPush).replace(std::string(kPush).find("aft]"), 3,
                                                            "sideways"))),
              HasSubstr("'sideways' is not one of fore, aft, up, down"));
  EXPECT_THAT(
      error("long", Bench(std::string(kPush).replace(std::string(kPush).find("0.5,"), 3, "9.0"))),
      HasSubstr("ends after duration_s"));
  EXPECT_THAT(
      error("force", Bench(std::string(kPush).replace(std::string(kPush).find("3, 5"), 1, "x"))),
      HasSubstr("'x' is not a number"));
  LoadOptions unknown;
  unknown.controllers = {"no_such_controller"};
  EXPECT_THAT(error("ctrl", Bench(kPush), unknown),
              HasSubstr("'no_such_controller' is neither a controller of"));
  EXPECT_THAT(error("none", Bench("")), HasSubstr("no battery"));
}

TEST(ExpandTrials, DrawsDependOnConditionAndTrialNotOnTheController) {
  const std::string mismatch =
      "  mismatch:\n"
      "    duration_s: 4\n    speed_mps: 0.2\n    max_velocity_error_mps: 0.1\n"
      "    ranges: {mass_scale: [0.85, 1.15], inertia_scale: [0.8, 1.2], com_offset_m: 0.01,\n"
      "             link_length_scale: [0.97, 1.03], motor_constant_scale: [0.9, 1.1],\n"
      "             rotor_inertia_scale: [0, 2], coulomb_friction_scale: [0, 2],\n"
      "             latency_s: [0, 0.006]}\n";
  const Spec spec = load_benchmark(WriteBenchmark("draws", Bench(kPush + mismatch)));
  const std::vector<Trial> trials = expand_trials(spec);
  ASSERT_EQ(trials.size(), 2u * 9u * 3u);
  const std::size_t per_controller = trials.size() / 2;
  for (std::size_t i = 0; i < per_controller; ++i) {
    const Trial& a = trials[i];
    const Trial& b = trials[i + per_controller];
    EXPECT_EQ(a.controller->name, "fixed");
    EXPECT_EQ(b.controller->name, "adaptive");
    EXPECT_EQ(a.draws, b.draws);
    EXPECT_EQ(a.cell.seed, 7u + static_cast<unsigned>(a.trial));
    EXPECT_EQ(OverrideValue(b.cell, "controller.adaptive.enabled"), "true");
    if (a.condition->battery == "push") {
      const double start = a.draws.at("push_start_s");
      EXPECT_GE(start, 5.0);
      EXPECT_LT(start, 5.6);
      EXPECT_EQ(OverrideValue(a.cell, "controller.hlip.velocity_desired_mps"), "0.2");
      // The resolved config the child runs holds the drawn push.
      char drawn[32];
      std::snprintf(drawn, sizeof(drawn), "start_s: %.6g", start);
      EXPECT_THAT(a.cell.config_yaml, HasSubstr(drawn));
    }
  }
  // Trials of one condition draw differently; a second expansion draws the same.
  EXPECT_NE(trials[0].draws, trials[1].draws);
  const std::vector<Trial> again = expand_trials(spec);
  for (std::size_t i = 0; i < trials.size(); ++i) {
    EXPECT_EQ(trials[i].draws, again[i].draws);
    EXPECT_EQ(trials[i].cell.config_yaml, again[i].cell.config_yaml);
    EXPECT_EQ(trials[i].cell.id, again[i].cell.id);
  }
  const Trial& model = trials[8 * 3];
  ASSERT_EQ(model.condition->battery, "mismatch");
  EXPECT_GE(model.draws.at("pelvis.mass_scale"), 0.85);
  EXPECT_LE(model.draws.at("pelvis.mass_scale"), 1.15);
  const double latency = model.draws.at("link_latency_s");
  EXPECT_DOUBLE_EQ(latency * 1000.0, std::round(latency * 1000.0));
  EXPECT_EQ(OverrideValue(model.cell, "sim.model_error.bodies.pelvis.mass_scale").empty(), false);
}

// Synthetic verdicts: held pushes fore at 3, 5 and 8 N where 8 N fails once in three.
TEST(Scorecard, HeldPush95IsTheLargestForceUpToWhichEveryCellPasses) {
  const Spec spec = load_benchmark(WriteBenchmark(
      "score", Bench("  push:\n    duration_s: 12\n    speed_mps: 0.2\n    start_s: 5\n"
                     "    phase_window_s: 0.6\n    directions: [fore, aft]\n"
                     "    durations_s: [held]\n    forces_N: [3, 5, 8]\n")));
  const std::vector<Trial> trials = expand_trials(spec);
  std::vector<TrialVerdict> verdicts;
  for (const auto& t : trials) {
    const bool fore = t.condition->words.at("direction") == "fore";
    const double force = t.condition->numbers.at("force_N");
    // fore: 8 N fails in trial 0; aft: 3 N fails in trial 2 (so aft has no force at 95 %).
    const bool fail = fore ? (force == 8.0 && t.trial == 0) : (force == 3.0 && t.trial == 2);
    verdicts.push_back(judge(*t.condition, {{"outcome", fail ? "fell" : "walked"},
                                            {"velocity_error_mps", 0.01},
                                            {"power_mean_W", 20.0}}));
  }
  const auto card = scorecard_json(spec, trials, verdicts, {"stride evaluate x", "today"});
  ASSERT_EQ(card["controllers"].size(), 2u);
  for (const auto& c : card["controllers"]) {
    EXPECT_EQ(c["headline"]["held_push_95_N"]["fore"], 5.0);
    EXPECT_TRUE(c["headline"]["held_push_95_N"]["aft"].is_null());
    EXPECT_TRUE(c["headline"]["pulse_1s_95_N"]["fore"].is_null());
    EXPECT_TRUE(c["headline"]["terrain_success_rate"].is_null());  // not run: null, not 0
    const auto& cell = c["cells"][2];                              // fore 8 N
    EXPECT_EQ(cell["id"], "push_held_fore_8N");
    EXPECT_EQ(cell["trials"], 3);
    EXPECT_EQ(cell["successes"], 2);
    EXPECT_NEAR(cell["success_rate"].get<double>(), 2.0 / 3.0, 1e-12);
    EXPECT_NEAR(cell["wilson95"][0].get<double>(), wilson_interval(2, 3).low, 1e-12);
    EXPECT_EQ(cell["failures"]["fell"], 1);
    EXPECT_TRUE(cell["condition"]["duration_s"].is_null());
    EXPECT_EQ(cell["metrics"]["walked_trials"], 2);
  }
  const std::string md = scorecard_markdown(card);
  EXPECT_THAT(md, HasSubstr("| push_held_fore_8N | 2/3 (0.21–0.94)"));
  EXPECT_THAT(md, HasSubstr("5 / —"));
}

TEST(Scorecard, MissingAndFailedTrialsAreCountedApartFromJudgedOnes) {
  const Spec spec = load_benchmark(
      WriteBenchmark("missing", Bench("  speed:\n    duration_s: 5\n    speeds_mps: [0.2]\n"
                                      "    max_velocity_error_mps: 0.05\n")));
  const std::vector<Trial> trials = expand_trials(spec);
  std::vector<TrialVerdict> verdicts(trials.size());  // all missing
  verdicts[0] = judge(*trials[0].condition,
                      {{"outcome", "walked"}, {"velocity_error_mps", 0.0}, {"cot", 4.0}});
  verdicts[1].state = TrialVerdict::State::kError;
  const auto card = scorecard_json(spec, trials, verdicts, {"c", "d"});
  const auto& cell = card["controllers"][0]["cells"][0];
  EXPECT_EQ(cell["trials"], 1);
  EXPECT_EQ(cell["errors"], 1);
  EXPECT_EQ(cell["missing"], 1);
  EXPECT_EQ(card["controllers"][0]["headline"]["cot_at_0p2"], 4.0);
  EXPECT_EQ(card["controllers"][1]["cells"][0]["trials"], 0);
  EXPECT_TRUE(card["controllers"][1]["cells"][0]["success_rate"].is_null());
  EXPECT_TRUE(card["controllers"][1]["headline"]["speed_error_mps"].is_null());
}

}  // namespace
}  // namespace stride::evaluate
