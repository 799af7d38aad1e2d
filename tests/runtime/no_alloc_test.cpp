// The control loop must not allocate: WalkingController::update() is counted for operator new
// over a real closed-loop walk (hold, touchdown, walking, stance switches).
#include <gtest/gtest.h>

#include "../support/update_allocations.hpp"
#include "control/walking_controller.hpp"
#include "runtime/scenario.hpp"
#include "sim/mujoco_backend.hpp"

namespace stride::runtime {
namespace {

TEST(ControlLoop, WalkingControllerUpdateNeverAllocates) {
  const Scenario s =
      load_scenario(STRIDE_CONFIG_DIR "/scenarios/rigid_walk.yaml", std::vector<Override>{});
  sim::MujocoBackend backend(s.robot, s.sim, s.seed);
  control::WalkingController controller(s.robot, s.controller);
  const long allocations = testing_support::count_update_allocations(
      backend, controller, static_cast<long>(6.0 * s.controller.rate_hz));
  ASSERT_EQ(controller.state().walk_state, WalkState::kWalking);
  ASSERT_GT(controller.state().steps, 10);  // stance switches happened inside the counted calls
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace stride::runtime
