// The example controller keeps the control-loop rule: RaibertWalker::update() is counted for
// operator new over a real closed-loop walk (hold, touchdown, walking, stance switches).
#include <gtest/gtest.h>

#include "../support/update_allocations.hpp"
#include "builtin/builtin.hpp"
#include "controllers/raibert_walker.hpp"
#include "runtime/scenario.hpp"

namespace stride::examples {
namespace {

TEST(RaibertWalkerLoop, UpdateNeverAllocates) {
  const runtime::Scenario s = runtime::load_scenario(
      STRIDE_CONFIG_DIR "/scenarios/raibert_walk.yaml", std::vector<runtime::Override>{});
  builtin::Built run = builtin::build(builtin::make_registry(), s, "sim");
  ASSERT_NE(dynamic_cast<RaibertWalker*>(run.controller.get()), nullptr);
  const long allocations = testing_support::count_update_allocations(
      *run.backend, *run.controller, static_cast<long>(5.0 * s.control_rate_hz));
  ASSERT_EQ(run.controller->state().walk_state, WalkState::kWalking);
  ASSERT_GT(run.controller->state().steps, 8);  // stance switches happened inside the counted calls
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace stride::examples
