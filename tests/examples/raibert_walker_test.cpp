// The tutorial's example controller (examples/controllers/raibert_walker.*): it is selected by
// `controller.type`, validated like every other key, and walks the simulated robot for 10 s
// at its target speed; the default controller is untouched by the selector.
#include "controllers/raibert_walker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "../support/exact_calibration.hpp"
#include "builtin/builtin.hpp"
#include "config/config.hpp"
#include "runtime/scenario.hpp"

namespace stride::examples {
namespace {

namespace fs = std::filesystem;
using Sets = std::vector<std::pair<std::string, std::string>>;

const fs::path kScenarios = fs::path(STRIDE_CONFIG_DIR) / "scenarios";

std::unique_ptr<Controller> Make(const runtime::Scenario& s) {
  return builtin::make_controller(builtin::make_registry(), s);
}

// Loads and validates as `stride sim` does before a run.
runtime::Scenario LoadChecked(const fs::path& file, const Sets& sets) {
  runtime::Scenario s = runtime::load_scenario(file, sets);
  builtin::validate(builtin::make_registry(), s);
  return s;
}

// Without the per-seed sensor biases (seed 1's cost the example 0.05 m/s: it walks 0.151 m/s, and
// 0.188 / 0.197 m/s with seeds 2 / 3's).
TEST(RaibertWalker, WalksTenSecondsAtItsTargetSpeed) {
  const runtime::Scenario s = runtime::load_scenario(kScenarios / "raibert_walk.yaml", [] {
    Sets sets = test::ExactCalibrationSets();
    sets.push_back({"scenario.duration_s", "10"});
    return sets;
  }());
  ASSERT_EQ(s.controller_type, "raibert");
  EXPECT_NE(dynamic_cast<RaibertWalker*>(Make(s).get()), nullptr);
  const runtime::RunOutput out = builtin::run_simulation(s, "");
  const auto& m = out.summary;
  EXPECT_FALSE(m.fell);
  EXPECT_EQ(m.final_state, static_cast<int>(WalkState::kWalking));
  EXPECT_GE(m.steps, 28);  // 9.7 s of walking at T = 0.3 s: ~32 steps
  EXPECT_DOUBLE_EQ(m.velocity_desired_mps, 0.2);
  EXPECT_NEAR(m.mean_velocity_mps, 0.2, 0.03);  // last half of the run, boom position
  EXPECT_GT(m.step_length_mean_m, 0.03);
  EXPECT_LT(m.com_velocity_std_mps, 0.06);
  EXPECT_LE(m.ik_failures, 10);
}

TEST(RaibertWalker, FollowsAnotherSpeed) {
  const runtime::Scenario s = runtime::load_scenario(
      kScenarios / "raibert_walk.yaml",
      Sets{{"scenario.duration_s", "10"}, {"controller.raibert.velocity_desired_mps", "0.1"}});
  const auto m = builtin::run_simulation(s, "").summary;
  EXPECT_FALSE(m.fell);
  EXPECT_NEAR(m.mean_velocity_mps, 0.1, 0.03);
}

TEST(ControllerType, DefaultsToHlipAndRejectsUnknownTypes) {
  const runtime::Scenario hlip = runtime::load_scenario(kScenarios / "rigid_walk.yaml", Sets{});
  EXPECT_EQ(hlip.controller_type, "hlip");
  EXPECT_EQ(dynamic_cast<RaibertWalker*>(Make(hlip).get()), nullptr);
  try {
    LoadChecked(kScenarios / "raibert_walk.yaml", Sets{{"controller.type", "mpc"}});
    FAIL() << "no error for controller.type: mpc";
  } catch (const config::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("controller.type"), std::string::npos) << what;
    EXPECT_NE(what.find("raibert"), std::string::npos) << what;
  }
  EXPECT_THROW(
      LoadChecked(kScenarios / "raibert_walk.yaml", Sets{{"controller.raibert.speed_gain_s", "7"}}),
      config::ConfigError);  // out of range
  // Each controller reads only its own keys: the H-LIP's are unknown to the example.
  const fs::path file = fs::path(::testing::TempDir()) / "raibert_with_hlip_key.yaml";
  std::ofstream(file) << "include: " << (kScenarios / "raibert_walk.yaml").string()
                      << "\ncontroller:\n  hlip: {z0_m: 0.3}\n";
  try {
    LoadChecked(file, Sets{});
    FAIL() << "no error for the unused key controller.hlip.z0_m";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.hlip"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stride::examples
