// The control loop: read -> update -> write -> log, once per control period.
// In simulation the back-end advances physics inside write(), so the loop is lockstep and a run
// is a pure function of its configuration and seed.
#pragma once

#include <span>

#include "core/interfaces.hpp"
#include "runtime/metrics.hpp"

namespace stride::runtime {

struct LoopOptions {
  double duration_s = 10.0;   ///< simulated time to run
  double after_fall_s = 0.5;  ///< keep logging this long after the controller fell
  double stop_at_s = -1.0;    ///< ask the controller to stop walking at this time (< 0: never)
};

struct LoopResult {
  long cycles = 0;
  double sim_time_s = 0.0;  ///< time of the last observation
  bool fell = false;
};

/// Runs the loop until duration_s (or after_fall_s past a fall); every cycle goes to each log.
/// Any exception puts the back-end into its safe state before it propagates.
LoopResult run_lockstep(Backend& backend, Controller& controller, const LoopOptions& options,
                        MetricsAccumulator& metrics, std::span<CycleLog* const> logs = {});

}  // namespace stride::runtime
