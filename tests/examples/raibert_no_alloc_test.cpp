// The example controller keeps the control-loop rule: RaibertWalker::update() is counted for
// operator new over a real closed-loop walk (hold, touchdown, walking, stance switches).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "controllers/raibert_walker.hpp"
#include "runtime/scenario.hpp"
#include "sim/mujoco_backend.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace stride::examples {
namespace {

TEST(RaibertWalkerLoop, UpdateNeverAllocates) {
  const runtime::Scenario s = runtime::load_scenario(
      STRIDE_CONFIG_DIR "/scenarios/raibert_walk.yaml", std::vector<runtime::Override>{});
  sim::MujocoBackend backend(s.robot, s.sim, s.seed);
  RaibertWalker controller(s.robot, s.raibert);
  Observation obs = backend.read();
  controller.reset(obs);
  const long cycles = static_cast<long>(5.0 * s.raibert.rate_hz);
  for (long i = 0; i < cycles; ++i) {
    g_counting = true;
    const JointCommand cmd = controller.update(obs);
    g_counting = false;
    backend.write(cmd);
    obs = backend.read();
  }
  ASSERT_EQ(controller.state().walk_state, WalkState::kWalking);
  ASSERT_GT(controller.state().steps, 8);  // stance switches happened inside the counted calls
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
}  // namespace stride::examples
