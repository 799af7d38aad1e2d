// Logging cost per control cycle for `stride bench`: the cycles of one closed-loop run replayed
// into the CSV and the MCAP sinks (real files in a temporary folder, page cache, chunk flushes
// included), timed per repetition.
#pragma once

#include "runtime/scenario.hpp"

namespace stride::bench {

struct LogCost {
  double csv_ns_per_cycle = 0.0;   ///< median over repetitions
  double mcap_ns_per_cycle = 0.0;  ///< median over repetitions
  double csv_bytes_per_cycle = 0.0;
  double mcap_bytes_per_cycle = 0.0;
  long cycles = 0;  ///< cycles per repetition
};

/// Records `seconds` of the scenario's closed loop, then writes those cycles `repetitions` + 1
/// times (the first is warm-up) through runtime::CsvLog and log::McapLog.
LogCost measure_log_cost(const runtime::Scenario& s, double seconds, int repetitions);

}  // namespace stride::bench
