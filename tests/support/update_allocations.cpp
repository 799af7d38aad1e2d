#include "update_allocations.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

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

namespace stride::testing_support {

long count_update_allocations(Backend& backend, Controller& controller, long cycles) {
  g_allocations = 0;
  Observation obs = backend.read();
  controller.reset(obs);
  for (long i = 0; i < cycles; ++i) {
    g_counting = true;
    const JointCommand cmd = controller.update(obs);
    g_counting = false;
    backend.write(cmd);
    obs = backend.read();
  }
  return g_allocations.load();
}

}  // namespace stride::testing_support
