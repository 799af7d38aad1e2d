// The paper's experiments as scenarios (config/scenarios): the 3 N push with the fixed and the
// adaptive stepping controller (§V-C), walking over a terrain track (§V-B), and the windowed
// metrics of summary.json (COM velocity, slip, power, cost of transport, push errors) held to the
// same numbers recomputed from the run's cycles.csv by their definitions (cycles_csv.hpp): power
// from the logged voltages and currents, COT from that power, the robot's mass, the world's
// gravity and the boom's distance, over the window summary.json states.
// Shortened runs: about 15 s of CPU in all.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "builtin/builtin.hpp"
#include "cycles_csv.hpp"
#include "model/rig_description.hpp"
#include "runtime/run_folder.hpp"
#include "runtime/scenario.hpp"
#include "sim/mujoco_backend.hpp"

namespace stride::runtime {
namespace {

namespace fs = std::filesystem;
using Sets = std::vector<std::pair<std::string, std::string>>;
using testing_support::CyclesCsv;
using testing_support::CycleWindow;

fs::path ScenarioFile(const std::string& name) {
  return fs::path(STRIDE_CONFIG_DIR) / "scenarios" / (name + ".yaml");
}

/// The summary's numbers recomputed from cycles.csv (NaN where the definition gives none).
struct FromCsv {
  CycleWindow last_half;
  double duration_s = 0.0;         // the last cycle's time + one period
  double mean_velocity_mps = NAN;  // boom x at the window's ends
  double step_velocity_error_mps = NAN;
  double distance_m = NAN;
  double power_W = NAN, mechanical_power_W = NAN;
  double cot = NAN, cot_mechanical = NAN;
  double com_mean_mps = NAN, com_std_mps = NAN;
  double slip_rms_mps = NAN;
  double push_before_mps = NAN, push_after_mps = NAN, push_step_length_after_m = NAN;
};

FromCsv Recompute(const Scenario& scenario, const nlohmann::json& summary, const CyclesCsv& c) {
  using namespace testing_support;
  FromCsv f;
  const double dt = 1.0 / scenario.control_rate_hz;
  f.last_half = LastHalf(summary);
  const CycleWindow& w = f.last_half;
  f.duration_s = c.at(c.rows.size() - 1, "time_s") + dt;
  const double x0 = c.at(RowAt(c, w.start_s), "base_x_m"), x1 = c.at(RowAt(c, w.end_s), "base_x_m");
  f.mean_velocity_mps = (x1 - x0) / w.length_s();
  f.distance_m = std::abs(x1 - x0);
  const double v_des = summary.at("velocity_desired_mps").get<double>();
  const std::vector<Touchdown> steps = Touchdowns(c);
  f.step_velocity_error_mps = MeanStepSpeedError(
      steps, [&](double t) { return w.contains(t); }, v_des);
  const double energy_J =
      SumOver(c, w, [&](std::size_t r) { return ElectricalPower_W(c, r); }) * dt;
  const double work_J = SumOver(c, w, [&](std::size_t r) { return MechanicalPower_W(c, r); }) * dt;
  f.power_W = energy_J / w.length_s();
  f.mechanical_power_W = work_J / w.length_s();
  const double weight_N = scenario.robot.total_mass_kg() * scenario.gravity_mps2;
  if (f.distance_m > 0.02) {
    f.cot = energy_J / (weight_N * f.distance_m);
    f.cot_mechanical = work_J / (weight_N * f.distance_m);
  }
  const double n = SumOver(c, w, [](std::size_t) { return 1.0; });
  f.com_mean_mps = SumOver(c, w, [&](std::size_t r) { return c.at(r, "com_xd_mps"); }) / n;
  const double com_sq = SumOver(c, w,
                                [&](std::size_t r) {
                                  const double v = c.at(r, "com_xd_mps");
                                  return v * v;
                                }) /
                        n;
  f.com_std_mps = std::sqrt(com_sq - f.com_mean_mps * f.com_mean_mps);
  const auto walking = [&](std::size_t r) {
    return c.at(r, "state") == static_cast<double>(WalkState::kWalking);
  };
  const double slip_sq = SumOver(c, w, [&](std::size_t r) {
    const double v = c.at(r, "stance_foot_xd_mps");
    return walking(r) ? v * v : 0.0;
  });
  f.slip_rms_mps = std::sqrt(slip_sq / SumOver(c, w, [&](std::size_t r) { return walking(r); }));
  if (summary.contains("push")) {
    const double push_s = summary["push"]["start_s"].get<double>();
    const auto before = [&](double t) { return t >= push_s - 3.0 - 5e-7 && t < push_s - 5e-7; };
    const auto after = [&](double t) { return t >= f.duration_s - 5.0 - 5e-7; };
    f.push_before_mps = MeanStepSpeedError(steps, before, v_des);
    f.push_after_mps = MeanStepSpeedError(steps, after, v_des);
    f.push_step_length_after_m = MeanStepLength(steps, after, 1);
  }
  return f;
}

struct RunResult {
  Scenario scenario;
  Summary summary;
  nlohmann::json json;  // summary.json as written
  FromCsv csv;          // what cycles.csv says
};

/// Runs the scenario; with `recompute`, with a run folder (this process's own: ctest runs tests
/// in parallel) whose cycles.csv it recomputes the summary from, then removes.
RunResult RunScenario(const std::string& name, double duration_s, Sets extra = {},
                      bool recompute = true) {
  Sets sets = {{"scenario.duration_s", std::to_string(duration_s)}};
  sets.insert(sets.end(), extra.begin(), extra.end());
  RunResult r{load_scenario(ScenarioFile(name), sets), {}, {}, {}};
  const fs::path dir = recompute ? fs::path(::testing::TempDir()) /
                                       ("stride_experiments_" + std::to_string(getpid())) / name
                                 : fs::path();
  if (recompute) fs::remove_all(dir);
  r.summary = builtin::run_simulation(r.scenario, dir).summary;
  r.json = nlohmann::json::parse(summary_json(r.scenario, r.summary));
  if (recompute) {
    r.csv = Recompute(r.scenario, r.json, testing_support::ReadCyclesCsv(dir / "cycles.csv"));
    fs::remove_all(dir);
  }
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

/// cycles.csv holds 9 significant digits: sums of a few thousand of them agree to ~1e-8.
constexpr double kCsvRelative = 1e-7;
void ExpectSame(double summary, double from_csv, const char* what) {
  EXPECT_NEAR(summary, from_csv, kCsvRelative * std::max(1.0, std::abs(from_csv)))
      << what << ": summary.json " << summary << ", from cycles.csv " << from_csv;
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

TEST(Windows, TheLastHalfIsTheLastHalf) {
  const RunResult& r = Chickpeas();
  // From the first 10 ms sample at or after half the run to its last cycle.
  EXPECT_GE(r.csv.last_half.start_s, 7.5 - 1e-9);
  EXPECT_LT(r.csv.last_half.start_s, 7.5 + 0.01);
  EXPECT_NEAR(r.csv.last_half.end_s, 15.0 - 1e-3, 1e-9);
  EXPECT_NEAR(r.csv.duration_s, r.summary.duration_s, 1e-9);
  EXPECT_EQ(r.json["windows"]["energy"], r.json["windows"]["speed"]);
}

// --- Push (§V-C) -------------------------------------------------------------------------------

void ExpectPushObject(const RunResult& r) {
  SCOPED_TRACE(r.scenario.name);
  EXPECT_EQ(r.summary.outcome, Outcome::kWalked) << r.summary.outcome_reason;
  EXPECT_FALSE(r.summary.fell) << "fault_flags " << r.summary.fault_flags;
  EXPECT_DOUBLE_EQ(r.summary.duration_s, kPushRun_s);
  ASSERT_TRUE(r.json.contains("push")) << r.json.dump(2);
  const auto& p = r.json["push"];
  ASSERT_TRUE(p.is_object());
  EXPECT_DOUBLE_EQ(p["start_s"].get<double>(), 15.0);  // the scenario's schedule
  for (const char* key : {"step_velocity_error_before_mps", "step_velocity_error_after_mps",
                          "step_length_mean_after_m"}) {
    ASSERT_TRUE(FiniteNumber(p, key)) << key << ": " << p.dump();
  }
  // Each step's mean speed from the boom position at its two touchdowns in cycles.csv: the
  // steps landing in 12..15 s and in 25..30 s.
  ExpectSame(p["step_velocity_error_before_mps"].get<double>(), r.csv.push_before_mps, "before");
  ExpectSame(p["step_velocity_error_after_mps"].get<double>(), r.csv.push_after_mps, "after");
  ExpectSame(p["step_length_mean_after_m"].get<double>(), r.csv.push_step_length_after_m,
             "step length after");
  EXPECT_TRUE(r.summary.has_push);
  EXPECT_DOUBLE_EQ(r.summary.push_step_velocity_error_after_mps,
                   p["step_velocity_error_after_mps"].get<double>());
}

TEST(PushExperiment, FixedRunReportsThePush) { ExpectPushObject(PushFixed()); }

TEST(PushExperiment, AdaptiveRunReportsThePush) { ExpectPushObject(PushAdaptive()); }

TEST(PushExperiment, TheFixedControllerIsPushedOffItsSpeed) {
  const Summary& s = PushFixed().summary;
  // Before the push it tracks 0.2 m/s; the held 3 N leaves a steady speed error.
  EXPECT_LT(s.push_step_velocity_error_before_mps, 0.1);
  EXPECT_GT(s.push_step_velocity_error_after_mps, 0.15);
  EXPECT_GT(s.push_step_velocity_error_after_mps, 2.0 * s.push_step_velocity_error_before_mps);
  EXPECT_GT(s.mean_velocity_mps, s.velocity_desired_mps + 0.1);  // pushed forwards
}

TEST(PushExperiment, AdaptationRejectsThePush) {
  // The paper's claim: adaptive S2S keeps the speed under the push, the fixed H-LIP gains do not.
  const Summary& fixed = PushFixed().summary;
  const Summary& adaptive = PushAdaptive().summary;
  EXPECT_LT(adaptive.push_step_velocity_error_after_mps, fixed.push_step_velocity_error_after_mps)
      << "adaptive " << adaptive.push_step_velocity_error_after_mps << " m/s, fixed "
      << fixed.push_step_velocity_error_after_mps << " m/s";
  EXPECT_LT(adaptive.push_step_velocity_error_after_mps,
            0.5 * fixed.push_step_velocity_error_after_mps);
  EXPECT_LT(std::abs(adaptive.mean_velocity_mps - adaptive.velocity_desired_mps),
            std::abs(fixed.mean_velocity_mps - fixed.velocity_desired_mps));
  // It adapts the step: shorter steps against the push than the fixed gains take.
  EXPECT_LT(adaptive.push_step_length_mean_after_m, fixed.push_step_length_mean_after_m);
}

TEST(PushExperiment, NoScheduleNoPushObject) {
  const RunResult r = RunScenario("rigid_walk", 3.0, {}, false);
  EXPECT_FALSE(r.summary.has_push);
  EXPECT_FALSE(r.json.contains("push"));
}

// --- Terrain (§V-B) ----------------------------------------------------------------------------

TEST(TerrainExperiment, ReportsTheWalkingMetrics) {
  const RunResult& r = Chickpeas();
  EXPECT_EQ(r.summary.outcome, Outcome::kWalked) << r.summary.outcome_reason;
  EXPECT_FALSE(r.summary.fell) << "fault_flags " << r.summary.fault_flags;
  ASSERT_EQ(sim::parse_sim_params(r.scenario.config.section("sim"),
                                  model::parse_rig_description(r.scenario.config.section("rig")),
                                  1e-3, 9.81)
                .terrain.blocks.size(),
            12u);
  for (const char* key : {"stance_slip_rms_mps", "com_velocity_mean_mps", "com_velocity_std_mps",
                          "power_mean_W", "cot", "cot_mechanical", "energy_window_J",
                          "distance_window_m", "step_velocity_error_mps"}) {
    EXPECT_TRUE(FiniteNumber(r.json, key)) << key << ": " << r.json.dump(2);
  }
  const Summary& s = r.summary;
  const FromCsv& c = r.csv;
  // Every number of the last half, from the logged columns.
  ExpectSame(s.mean_velocity_mps, c.mean_velocity_mps, "mean velocity");
  ExpectSame(s.step_velocity_error_mps, c.step_velocity_error_mps, "per-step speed error");
  ExpectSame(s.distance_window_m, c.distance_m, "distance");
  ExpectSame(s.power_mean_W, c.power_W, "power from V I");
  ExpectSame(s.energy_window_J, c.power_W * c.last_half.length_s(), "energy");
  ExpectSame(s.cot, c.cot, "COT from power, mass, gravity, distance");
  ExpectSame(s.cot_mechanical, c.cot_mechanical, "mechanical COT from tau w");
  ExpectSame(s.com_velocity_mean_mps, c.com_mean_mps, "COM velocity mean");
  ExpectSame(s.com_velocity_std_mps, c.com_std_mps, "COM velocity std");
  ExpectSame(s.stance_slip_rms_mps, c.slip_rms_mps, "stance slip RMS");
  // 0.2 m/s over the last 7.5 s: the boom covers 1.5 m (the speed is tracked to 2 cm/s).
  EXPECT_NEAR(s.distance_window_m, 0.2 * c.last_half.length_s(), 0.02 * c.last_half.length_s());
  // The COM and the boom axis move together on average (one is ground truth, the other the
  // boom's joint); the COM's speed swings within each step.
  EXPECT_NEAR(s.com_velocity_mean_mps, s.mean_velocity_mps, 0.02);
  EXPECT_GT(s.com_velocity_std_mps, 0.0);
  EXPECT_LT(s.com_velocity_std_mps, 0.2);
  // The motors draw more than they deliver (the rest heats the windings): electrical power is
  // above the positive mechanical power, so the electrical COT is above the mechanical one.
  EXPECT_GT(c.mechanical_power_W, 0.0);
  EXPECT_GT(s.power_mean_W, c.mechanical_power_W);
  EXPECT_LT(s.cot_mechanical, s.cot);
  // On grains the stance foot slides: some slip, which rigid ground would not have.
  EXPECT_GT(s.stance_slip_rms_mps, 0.0);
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
  const RunResult r =
      RunScenario(c.scenario, 15.0, {{"scenario.seed", std::to_string(c.seed)}}, false);
  const Summary& s = r.summary;
  EXPECT_FALSE(s.fell) << c.scenario << " seed " << c.seed << ": fault_flags " << s.fault_flags;
  // Each seed draws its own sensor biases, which shift the plain H-LIP's speed by up to ~0.06 m/s
  // (docs/controller.md; pebbles seed 3: 0.163 m/s).
  EXPECT_NEAR(s.mean_velocity_mps, 0.2, 0.06);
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
  // The speed integrator holds the boom still: this test is about the metric in place, and the
  // plain H-LIP drifts by up to a few cm/s in place (docs/controller.md).
  const RunResult r =
      RunScenario("rigid_walk_integrator", 15.0, {{"controller.hlip.velocity_desired_mps", "0"}});
  const Summary& s = r.summary;
  EXPECT_EQ(s.outcome, Outcome::kWalked) << s.outcome_reason;
  EXPECT_DOUBLE_EQ(s.velocity_desired_mps, 0.0);
  EXPECT_GT(s.steps, 20);  // it does step
  // In place: the boom moves less than the 2 cm below which a COT would divide by noise.
  ExpectSame(s.distance_window_m, r.csv.distance_m, "distance");
  EXPECT_LT(r.csv.distance_m, 0.02);
  EXPECT_TRUE(std::isnan(s.cot));
  EXPECT_TRUE(std::isnan(s.cot_mechanical));
  ASSERT_TRUE(r.json.contains("cot"));
  EXPECT_TRUE(r.json["cot"].is_null()) << r.json["cot"];
  EXPECT_TRUE(r.json["cot_mechanical"].is_null()) << r.json["cot_mechanical"];
  // Stepping in place still draws power: the same number from the logged V and I.
  ASSERT_TRUE(FiniteNumber(r.json, "power_mean_W"));
  ExpectSame(s.power_mean_W, r.csv.power_W, "power from V I");
  EXPECT_GT(s.power_mean_W, r.csv.mechanical_power_W);
  ExpectSame(s.energy_window_J, r.csv.power_W * r.csv.last_half.length_s(), "energy");
  ExpectSame(s.com_velocity_mean_mps, r.csv.com_mean_mps, "COM velocity mean");
  EXPECT_NEAR(s.com_velocity_mean_mps, 0.0, 0.02);
}

}  // namespace
}  // namespace stride::runtime
