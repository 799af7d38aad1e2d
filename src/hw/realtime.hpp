// Real-time pacing of the hardware loop: absolute-deadline sleeps (no drift), overrun counting,
// and the optional process settings (SCHED_FIFO, mlockall, CPU pinning) that fail soft: without
// permission the loop still runs, with a warning saying what was not applied and why.
#pragma once

#include <time.h>

#include <cstdint>
#include <string>
#include <vector>

namespace stride::hw {

struct RealtimeOptions {
  bool sched_fifo = false;
  int priority = 80;  ///< SCHED_FIFO priority 1..99
  bool lock_memory = false;
  int cpu = -1;  ///< pin to this CPU (-1: no pinning)
};

/// Applies the options to the calling thread/process; returns one warning per option that could
/// not be applied (empty: all applied). Never throws.
std::vector<std::string> apply_realtime(const RealtimeOptions& options) noexcept;

/// SIGINT/SIGTERM set a process-wide flag (a signal handler can reach nothing else) that the
/// hardware loop polls once per cycle; a second signal restores the default action.
void install_interrupt_handler() noexcept;
bool interrupt_requested() noexcept;
void clear_interrupt() noexcept;

/// Sleeps to absolute deadlines start + k * period on CLOCK_MONOTONIC.
class RtPacer {
 public:
  explicit RtPacer(double period_s);
  /// Restarts the schedule now.
  void start() noexcept;
  /// Sleeps until the next deadline. If that deadline has already passed (the cycle overran),
  /// counts an overrun and re-bases the schedule on now instead of running a burst of late cycles.
  void wait() noexcept;
  long overruns() const { return overruns_; }
  long cycles() const { return cycles_; }
  /// Largest lateness of a wake-up behind its deadline, seconds.
  double max_wake_latency_s() const { return max_latency_ns_ * 1e-9; }
  double period_s() const { return static_cast<double>(period_ns_) * 1e-9; }
  /// Seconds since start().
  double elapsed_s() const noexcept;

 private:
  std::int64_t period_ns_;
  std::int64_t start_ns_ = 0;
  std::int64_t next_ns_ = 0;
  long overruns_ = 0;
  long cycles_ = 0;
  std::int64_t max_latency_ns_ = 0;
};

}  // namespace stride::hw
