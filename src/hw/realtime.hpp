// The optional process settings of the hardware loop (SCHED_FIFO, mlockall, CPU pinning) that fail
// soft: without permission the loop still runs, with a warning saying what was not applied and
// why; and the Ctrl-C flag the loop polls. Pacing itself is the loop's (runtime/pacer.hpp).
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

}  // namespace stride::hw
