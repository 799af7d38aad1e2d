// The control loop must not allocate: WalkingController::update() alone, and the whole loop of a
// logged run (controller, physics, metrics, the log ring that feeds cycles.csv and log.mcap) are
// counted for operator new over a real closed-loop walk (hold, touchdown, walking, stance
// switches).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "../support/update_allocations.hpp"
#include "builtin/builtin.hpp"
#include "runtime/run_folder.hpp"
#include "runtime/scenario.hpp"

namespace stride::runtime {
namespace {

Scenario RigidWalk(double duration_s, const std::string& faults = "[]") {
  return load_scenario(
      STRIDE_CONFIG_DIR "/scenarios/rigid_walk.yaml",
      std::vector<std::pair<std::string, std::string>>{
          {"scenario.duration_s", std::to_string(duration_s)}, {"sim.faults", faults}});
}

TEST(ControlLoop, WalkingControllerUpdateNeverAllocates) {
  const Scenario s = RigidWalk(6.0);
  builtin::Built run = builtin::build(builtin::make_registry(), s, "sim");
  const long allocations = testing_support::count_update_allocations(
      *run.backend, *run.controller, static_cast<long>(6.0 * s.control_rate_hz));
  ASSERT_EQ(run.controller->state().walk_state, WalkState::kWalking);
  ASSERT_GT(run.controller->state().steps,
            10);  // stance switches happened inside the counted calls
  EXPECT_EQ(allocations, 0);
}

// A deployed policy (controller.type hlip_policy): the observation, the MLP and the H-LIP, every
// tick (ticks_per_step 1), with a policy whose actions are not zero.
TEST(ControlLoop, PolicyControllerUpdateNeverAllocates) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("stride-noalloc-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::string w1, w2;
  for (int r = 0; r < 8; ++r) {
    w1 += std::string(r ? "," : "") + "[";
    for (int c = 0; c < 21; ++c) w1 += std::string(c ? "," : "") + (c == r ? "0.5" : "0.01");
    w1 += "]";
  }
  for (int r = 0; r < 2; ++r) w2 += std::string(r ? "," : "") + "[0.1,0,0,0,0,0,0,-0.1]";
  std::string ones, zeros;
  for (int c = 0; c < 21; ++c) {
    ones += std::string(c ? "," : "") + "1";
    zeros += std::string(c ? "," : "") + "0";
  }
  const std::filesystem::path policy = dir / "policy.json";
  {
    std::ofstream(policy) << R"({"format": "stride-mlp-1", "observation": [)"
                          << R"("right_hip_rad","right_knee_rad","left_hip_rad","left_knee_rad",)"
                          << R"("right_hip_radps","right_knee_radps","left_hip_radps",)"
                          << R"("left_knee_radps","pelvis_pitch_rad","pelvis_pitch_rate_radps",)"
                          << R"("pelvis_accel_x_mps2","pelvis_accel_y_mps2","pelvis_accel_z_mps2",)"
                          << R"("boom_forward_speed_mps","contact_right","contact_left",)"
                          << R"("velocity_desired_mps","hlip_stance_right","hlip_step_phase",)"
                          << R"("hlip_p_m","hlip_v_mps"], "obs_mean": [)" << zeros
                          << "], \"obs_std\": [" << ones << "], \"layers\": [{\"weight\": [" << w1
                          << "], \"bias\": [0,0,0,0,0,0,0,0], \"activation\": \"tanh\"},"
                          << "{\"weight\": [" << w2 << "], \"bias\": [0,0]}]}";
  }
  // policy_file is not a key of rigid_walk: add it through a scenario that includes it.
  const std::filesystem::path file = dir / "policy_walk.yaml";
  std::ofstream(file) << "include: " STRIDE_CONFIG_DIR "/scenarios/rigid_walk.yaml\n"
                      << "controller: {type: hlip_policy, policy_file: " << policy.string()
                      << "}\n";
  const Scenario ps = load_scenario(
      file, std::vector<std::pair<std::string, std::string>>{{"scenario.duration_s", "6"}});
  builtin::Built run = builtin::build(builtin::make_registry(), ps, "sim");
  const long allocations = testing_support::count_update_allocations(
      *run.backend, *run.controller, static_cast<long>(6.0 * ps.control_rate_hz));
  std::filesystem::remove_all(dir);
  ASSERT_EQ(run.controller->state().walk_state, WalkState::kWalking);
  ASSERT_GT(run.controller->state().steps, 10);
  EXPECT_EQ(allocations, 0);
}

// Faults that act inside the counted cycles without tripping a check (a latched fault writes its
// reason once, which is allowed to allocate): every hook of the fault injection runs per cycle.
const char* const kQuietFaults =
    "[{type: encoder_lost_counts, joint: left_hip, start_s: 3.0, duration_s: 1.0, fraction: 0.1},"
    " {type: imu_bias, imu: pelvis, start_s: 3.0, gyro_radps: 0.005},"
    " {type: contact_bounce, foot: right, start_s: 3.0, duration_s: 1.0, rate_hz: 20,"
    " pulse_s: 0.001},"
    " {type: link_loss, start_s: 3.5, duration_s: 1.0, fraction: 0.2},"
    " {type: link_delay, start_s: 4.5, duration_s: 0.5, delay_s: 0.01}]";

class LoggedRun : public ::testing::TestWithParam<const char*> {};

TEST_P(LoggedRun, ItsLoopNeverAllocates) {
  const Scenario s = RigidWalk(6.0, GetParam());
  builtin::Built built = builtin::build(builtin::make_registry(), s, "sim");
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "stride_no_alloc_logged";
  std::filesystem::remove_all(dir);
  RunFolder folder(dir, s);
  // From 1 s (the logs. first chunk is under way) to 5.9 s, before the files are finished:
  // steps and the ramp to speed are inside.
  testing_support::LoopAllocationCounter counter(1000, 5900);
  CycleSink* sinks[] = {&counter};
  RunOptions options;
  options.folder = &folder;
  options.sinks = sinks;
  const RunOutput out = run(s, *built.backend, *built.controller, options);
  folder.finish(out.summary);
  ASSERT_GT(out.summary.steps, 10);
  EXPECT_EQ(counter.counted_cycles(), 4900);
  EXPECT_EQ(counter.allocations(), 0);
  if (out.summary.has_faults) {
    EXPECT_EQ(out.summary.outcome, Outcome::kWalked) << out.summary.outcome_reason;
    EXPECT_EQ(out.summary.faults.injected, 5);
  }
}

INSTANTIATE_TEST_SUITE_P(ControlLoop, LoggedRun, ::testing::Values("[]", kQuietFaults),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           return std::string(info.index == 0 ? "WithoutFaults" : "WithFaults");
                         });

}  // namespace
}  // namespace stride::runtime
