#include "hw/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <csignal>
#include <cstring>

namespace stride::hw {

namespace {
volatile std::sig_atomic_t g_interrupted = 0;  // written only by the signal handler

extern "C" void on_interrupt(int sig) {
  g_interrupted = 1;
  std::signal(sig, SIG_DFL);  // a second Ctrl-C kills, should the stop sequence ever hang
}
}  // namespace

void install_interrupt_handler() noexcept {
  g_interrupted = 0;
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
}
bool interrupt_requested() noexcept { return g_interrupted != 0; }
void clear_interrupt() noexcept { g_interrupted = 0; }

std::vector<std::string> apply_realtime(const RealtimeOptions& o) noexcept {
  std::vector<std::string> warnings;
  try {
    if (o.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
      warnings.push_back(std::string("mlockall not applied: ") + std::strerror(errno) +
                         " (needs CAP_IPC_LOCK or a memlock ulimit; page faults may add latency)");
    }
    if (o.cpu >= 0) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(o.cpu, &set);
      if (const int e = pthread_setaffinity_np(pthread_self(), sizeof set, &set); e != 0) {
        warnings.push_back("CPU pinning to " + std::to_string(o.cpu) +
                           " not applied: " + std::strerror(e));
      }
    }
    if (o.sched_fifo) {
      sched_param sp{};
      sp.sched_priority = o.priority;
      if (const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp); e != 0) {
        warnings.push_back("SCHED_FIFO priority " + std::to_string(o.priority) + " not applied: " +
                           std::strerror(e) + " (needs root, CAP_SYS_NICE or an rtprio ulimit)");
      }
    }
  } catch (...) {
  }
  return warnings;
}

}  // namespace stride::hw
