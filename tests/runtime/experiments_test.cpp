// The paper's experiments as scenarios (config/scenarios): the 3 N push with the fixed and the
// adaptive stepping controller (§V-C), walking over a terrain track (§V-B), and the windowed
// metrics of summary.json (COM velocity, slip, power, cost of transport, push errors).
// Shortened runs: about 10 s of CPU in all.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "builtin/builtin.hpp"
#include "runtime/run_folder.hpp"
#include "runtime/scenario.hpp"
#include "sim/mujoco_backend.hpp"

namespace stride::runtime {
namespace {

namespace fs = std::filesystem;
using Sets = std::vector<std::pair<std::string, std::string>>;

fs::path ScenarioFile(const std::string& name) {
  return fs::path(STRIDE_CONFIG_DIR) / "scenarios" / (name + ".yaml");
}

struct RunResult {
  Scenario scenario;
  Summary summary;
  nlohmann::json json;  // summary.json as written
};

RunResult RunScenario(const std::string& name, double duration_s, Sets extra = {}) {
  Sets sets = {{"scenario.duration_s", std::to_string(duration_s)}};
  sets.insert(sets.end(), extra.begin(), extra.end());
  RunResult r{load_scenario(ScenarioFile(name), sets), {}, {}};
  r.summary = builtin::run_simulation(r.scenario, "").summary;
  r.json = nlohmann::json::parse(summary_json(r.scenario, r.summary));
  return r;
}

/// The summary without the two numbers that measure the host, not the run.
nlohmann::json WithoutTiming(nlohmann::json j) {
  j.erase("wall_time_s");
  j.erase("real_time_factor");
  return j;
}

bool FiniteNumber(const nlohmann::json& j, const std::string& key) {
  return j.contains(key) && j[key].is_number() && std::isfinite(j[key].get<double>());
}

// Each run once per test binary (gtest runs the tests of one process in order; ctest runs each
// test in its own process, so a test only pays for the runs it uses).
constexpr double kPushRun_s = 30.0;  // the push at 15 s, its last 5 s at 25..30 s
const RunResult& PushFixed() {
  static const RunResult r = RunScenario("push_3N_fixed", kPushRun_s);
  return r;
}
const RunResult& PushAdaptive() {
  static const RunResult r = RunScenario("push_3N_adaptive", kPushRun_s);
  return r;
}
const RunResult& Chickpeas() {
  static const RunResult r = RunScenario("terrain_chickpeas", 15.0);
  return r;
}

// --- Push (§V-C) -------------------------------------------------------------------------------

void ExpectPushObject(const RunResult& r) {
  SCOPED_TRACE(r.scenario.name);
  EXPECT_FALSE(r.summary.fell) << "fault_flags " << r.summary.fault_flags;
  EXPECT_DOUBLE_EQ(r.summary.duration_s, kPushRun_s);
  ASSERT_TRUE(r.json.contains("push")) << r.json.dump(2);
  const auto& p = r.json["push"];
  ASSERT_TRUE(p.is_object());
  EXPECT_DOUBLE_EQ(p["start_s"].get<double>(), 15.0);
  EXPECT_TRUE(FiniteNumber(p, "velocity_error_before_mps")) << p.dump();
  EXPECT_TRUE(FiniteNumber(p, "velocity_error_after_mps")) << p.dump();
  EXPECT_TRUE(FiniteNumber(p, "step_length_mean_after_m")) << p.dump();
  EXPECT_GE(p["velocity_error_before_mps"].get<double>(), 0.0);
  EXPECT_GE(p["velocity_error_after_mps"].get<double>(), 0.0);
  EXPECT_TRUE(r.summary.has_push);
  EXPECT_DOUBLE_EQ(r.summary.push_velocity_error_after_mps,
                   p["velocity_error_after_mps"].get<double>());
}

TEST(PushExperiment, FixedRunReportsThePush) { ExpectPushObject(PushFixed()); }

TEST(PushExperiment, AdaptiveRunReportsThePush) { ExpectPushObject(PushAdaptive()); }

TEST(PushExperiment, TheFixedControllerIsPushedOffItsSpeed) {
  const Summary& s = PushFixed().summary;
  // Before the push it tracks 0.2 m/s; the held 3 N leaves a steady speed error.
  EXPECT_LT(s.push_velocity_error_before_mps, 0.1);
  EXPECT_GT(s.push_velocity_error_after_mps, 0.15);
  EXPECT_GT(s.push_velocity_error_after_mps, 2.0 * s.push_velocity_error_before_mps);
  EXPECT_GT(s.mean_velocity_mps, s.velocity_desired_mps + 0.1);  // pushed forwards
}

TEST(PushExperiment, AdaptationRejectsThePush) {
  // The paper's claim: adaptive S2S keeps the speed under the push, the fixed H-LIP gains do not.
  const Summary& fixed = PushFixed().summary;
  const Summary& adaptive = PushAdaptive().summary;
  EXPECT_LT(adaptive.push_velocity_error_after_mps, fixed.push_velocity_error_after_mps)
      << "adaptive " << adaptive.push_velocity_error_after_mps << " m/s, fixed "
      << fixed.push_velocity_error_after_mps << " m/s";
  EXPECT_LT(adaptive.push_velocity_error_after_mps, 0.5 * fixed.push_velocity_error_after_mps);
  EXPECT_LT(std::abs(adaptive.mean_velocity_mps - adaptive.velocity_desired_mps),
            std::abs(fixed.mean_velocity_mps - fixed.velocity_desired_mps));
  // It adapts the step: shorter steps against the push than the fixed gains take.
  EXPECT_LT(adaptive.push_step_length_mean_after_m, fixed.push_step_length_mean_after_m);
}

TEST(PushExperiment, NoScheduleNoPushObject) {
  const RunResult r = RunScenario("rigid_walk", 3.0);
  EXPECT_FALSE(r.summary.has_push);
  EXPECT_FALSE(r.json.contains("push"));
}

// --- Terrain (§V-B) ----------------------------------------------------------------------------

TEST(TerrainExperiment, ReportsTheWalkingMetrics) {
  const RunResult& r = Chickpeas();
  EXPECT_FALSE(r.summary.fell) << "fault_flags " << r.summary.fault_flags;
  ASSERT_EQ(
      sim::parse_sim_params(r.scenario.config.section("sim"), 1e-3, 9.81).terrain.blocks.size(),
      12u);
  for (const char* key : {"stance_slip_rms_mps", "com_velocity_mean_mps", "com_velocity_std_mps",
                          "power_mean_W", "cot", "cot_mechanical"}) {
    EXPECT_TRUE(FiniteNumber(r.json, key)) << key << ": " << r.json.dump(2);
  }
  const Summary& s = r.summary;
  // 0.2 m/s over 15 s: it reaches the chickpeas (from x = 0.4 m) and walks across blocks.
  EXPECT_GT(s.distance_m, 1.5);
  EXPECT_NEAR(s.com_velocity_mean_mps, s.mean_velocity_mps, 0.02);
  EXPECT_NEAR(s.com_velocity_mean_mps, 0.2, 0.05);
  EXPECT_GT(s.com_velocity_std_mps, 0.0);
  EXPECT_LT(s.com_velocity_std_mps, 0.2);
  EXPECT_GT(s.stance_slip_rms_mps, 0.0);
  EXPECT_LT(s.stance_slip_rms_mps, 0.3);
  EXPECT_GT(s.power_mean_W, 0.0);
  EXPECT_LT(s.power_mean_W, 200.0);
  EXPECT_GT(s.cot, 0.0);
  EXPECT_GT(s.cot_mechanical, 0.0);
  // Positive joint work is part of the electrical energy drawn (the rest heats the windings).
  EXPECT_LT(s.cot_mechanical, s.cot);
  // The windowed COT is power over weight times speed.
  const double weight_N = r.scenario.robot.total_mass_kg() * 9.81;
  EXPECT_NEAR(s.cot, s.power_mean_W / (weight_N * std::abs(s.mean_velocity_mps)), 1e-9 * s.cot);
}

TEST(TerrainExperiment, IsDeterministic) {
  const RunResult again = RunScenario("terrain_chickpeas", 15.0);
  EXPECT_EQ(WithoutTiming(Chickpeas().json), WithoutTiming(again.json))
      << WithoutTiming(Chickpeas().json).dump(2) << "\nvs\n"
      << WithoutTiming(again.json).dump(2);
}

// Seeds that fell on rough ground (IK fault after a runaway, at 9.7-12.7 s) while the LIP
// filter's bandwidth let the contact-point jumps on grains through as velocity spikes into the
// step planner (docs/terrain.md, "Why seeds fell"). 15 s each covers the old falls.
struct RoughCase {
  const char* scenario;
  int seed;
};

void PrintTo(const RoughCase& c, std::ostream* os) { *os << c.scenario << " seed " << c.seed; }

class RoughTerrainWalk : public ::testing::TestWithParam<RoughCase> {};

TEST_P(RoughTerrainWalk, DoesNotFall) {
  const RoughCase c = GetParam();
  const RunResult r = RunScenario(c.scenario, 15.0, {{"scenario.seed", std::to_string(c.seed)}});
  const Summary& s = r.summary;
  EXPECT_FALSE(s.fell) << c.scenario << " seed " << c.seed << ": fault_flags " << s.fault_flags;
  EXPECT_NEAR(s.mean_velocity_mps, 0.2, 0.02);
  // The runaway before the old falls showed as COM velocity std 0.2-0.4 m/s.
  EXPECT_LT(s.com_velocity_std_mps, 0.1);
}

INSTANTIATE_TEST_SUITE_P(FormerFalls, RoughTerrainWalk,
                         ::testing::Values(RoughCase{"terrain_clay_pebbles", 2},
                                           RoughCase{"terrain_chickpeas", 4},
                                           RoughCase{"terrain_pebbles", 3}),
                         [](const ::testing::TestParamInfo<RoughCase>& i) {
                           return std::string(i.param.scenario) + "_seed" +
                                  std::to_string(i.param.seed);
                         });

// --- Stepping in place -------------------------------------------------------------------------

TEST(SteppingInPlace, CostOfTransportIsNull) {
  const RunResult r =
      RunScenario("rigid_walk", 15.0, {{"controller.hlip.velocity_desired_mps", "0"}});
  const Summary& s = r.summary;
  EXPECT_FALSE(s.fell);
  EXPECT_DOUBLE_EQ(s.velocity_desired_mps, 0.0);
  EXPECT_GT(s.steps, 20);  // it does step
  EXPECT_LT(s.distance_m, 0.05);
  EXPECT_TRUE(std::isnan(s.cot));
  EXPECT_TRUE(std::isnan(s.cot_mechanical));
  ASSERT_TRUE(r.json.contains("cot"));
  EXPECT_TRUE(r.json["cot"].is_null()) << r.json["cot"];
  EXPECT_TRUE(r.json["cot_mechanical"].is_null()) << r.json["cot_mechanical"];
  // Stepping in place still draws power.
  ASSERT_TRUE(FiniteNumber(r.json, "power_mean_W"));
  EXPECT_GT(s.power_mean_W, 1.0);
  EXPECT_LT(s.power_mean_W, 200.0);
  EXPECT_TRUE(FiniteNumber(r.json, "energy_J"));
  EXPECT_NEAR(s.com_velocity_mean_mps, 0.0, 0.02);
}

}  // namespace
}  // namespace stride::runtime
