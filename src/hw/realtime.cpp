#include "hw/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <csignal>
#include <cstring>

namespace stride::hw {

namespace {
std::int64_t now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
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

RtPacer::RtPacer(double period_s) : period_ns_(static_cast<std::int64_t>(period_s * 1e9 + 0.5)) {}

void RtPacer::start() noexcept {
  start_ns_ = now_ns();
  next_ns_ = start_ns_;
  overruns_ = 0;
  cycles_ = 0;
  max_latency_ns_ = 0;
}

void RtPacer::wait() noexcept {
  next_ns_ += period_ns_;
  ++cycles_;
  const std::int64_t now = now_ns();
  if (now > next_ns_) {
    ++overruns_;
    next_ns_ = now;
    return;
  }
  timespec ts{static_cast<time_t>(next_ns_ / 1000000000LL),
              static_cast<long>(next_ns_ % 1000000000LL)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  const std::int64_t late = now_ns() - next_ns_;
  if (late > max_latency_ns_) max_latency_ns_ = late;
}

double RtPacer::elapsed_s() const noexcept {
  return static_cast<double>(now_ns() - start_ns_) * 1e-9;
}

}  // namespace stride::hw
