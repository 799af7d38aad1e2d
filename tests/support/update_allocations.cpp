#include "update_allocations.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
// Per thread: only the thread being measured counts.
thread_local bool t_counting = false;
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (t_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace stride::testing_support {

long count_update_allocations(Backend& backend, Controller& controller, long cycles) {
  g_allocations = 0;
  Observation obs = backend.read();
  controller.reset(obs);
  for (long i = 0; i < cycles; ++i) {
    t_counting = true;
    const JointCommand cmd = controller.update(obs);
    t_counting = false;
    backend.write(cmd);
    obs = backend.read();
  }
  return g_allocations.load();
}

LoopAllocationCounter::~LoopAllocationCounter() { t_counting = false; }

void LoopAllocationCounter::write(const CycleRecord&) {
  if (cycle_ == from_) {
    g_allocations = 0;
    t_counting = true;
  }
  if (cycle_ == to_) t_counting = false;
  if (cycle_ >= from_ && cycle_ < to_) ++counted_;
  ++cycle_;
}

void LoopAllocationCounter::end() { t_counting = false; }

long LoopAllocationCounter::allocations() const { return g_allocations.load(); }

}  // namespace stride::testing_support
