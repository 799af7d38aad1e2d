// The measurements behind `stride bench`: the controller tick, the whole closed loop (with and
// without the run folder's logs) and bare mj_step on the same generated model, each repeated and
// summarised by the median of the repetitions. Every closed loop is runtime::run_lockstep, the
// loop every run uses; only the tick replay calls the controller itself. Self-contained timing
// (std::chrono::steady_clock), no benchmark framework, so the CLI can run it anywhere the simulator
// runs.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/scenario.hpp"

namespace stride::bench {

struct BenchSettings {
  double seconds = 10.0;  ///< simulated walking time of each timed window
  int repetitions = 5;    ///< timed repetitions per measurement (one more is run as warm-up)
};

/// The robot did not reach, or did not keep, a steady walk: numbers would not describe walking.
class BenchWalkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Per-call time distribution of one repetition.
struct CallTimes {
  double median_ns = 0.0;
  double p90_ns = 0.0;
  double p99_ns = 0.0;
  double max_ns = 0.0;
};

/// Every value is the median over the repetitions; per_rep_* keep the individual repetitions.
struct BenchResult {
  double control_rate_hz = 0.0;
  int physics_steps_per_cycle = 0;
  long timed_cycles = 0;      ///< control cycles in one timed window
  double warmup_sim_s = 0.0;  ///< simulated time before each timed window (start + settling)

  // The scenario's controller's update() replayed on recorded walking observations.
  CallTimes update;
  bool replay_matches_live = true;  ///< every replayed command equals the live run's
  double ik_iterations_mean = 0.0;
  // The same call timed inside the live closed loop (physics in between: colder caches).
  CallTimes update_live;
  double timer_overhead_ns = 0.0;  ///< median of two back-to-back steady_clock::now()

  /// runtime::run_lockstep over the timed window, no sinks but the bench's own: physics steps
  /// per wall second.
  double closed_loop_steps_per_s = 0.0;
  /// The same loop with a runtime::RunFolder's logs (cycles.csv, log.mcap with the scenario's
  /// settings, writer thread) fed the window's cycles, timed until run_lockstep returns (ring
  /// drained, files closed).
  double closed_loop_logged_steps_per_s = 0.0;
  double logged_over_closed_loop = 0.0;       ///< per repetition logged / closed loop, median
  double log_closed_loop_ns_per_cycle = 0.0;  ///< (logged - unlogged wall time) / timed cycles
  /// Bare mj_step, zero control, from the state the timed window starts in. Unsupported, the
  /// robot slumps: its contacts differ from walking (see raw_contacts_mean).
  double raw_steps_per_s = 0.0;
  double raw_over_closed_loop = 0.0;  ///< per repetition raw / closed loop, then the median
  /// Bare mj_step redoing the walk's own physics (each cycle's recorded start state and
  /// voltages): the physics share of the closed loop, on the same contacts.
  double replay_steps_per_s = 0.0;
  double replay_over_closed_loop = 0.0;
  double replay_contacts_mean = 0.0;
  double real_time_factor = 0.0;
  double closed_loop_contacts_mean = 0.0;  ///< mean mjData::ncon after each control cycle
  double raw_contacts_mean = 0.0;          ///< mean ncon after each bare mj_step

  // Logging cost per cycle (bench/bench_log.hpp): the walk's cycles written through each sink.
  double log_csv_ns_per_cycle = 0.0;
  double log_mcap_ns_per_cycle = 0.0;
  double log_csv_bytes_per_cycle = 0.0;
  double log_mcap_bytes_per_cycle = 0.0;

  std::vector<double> per_rep_update_median_ns;
  std::vector<double> per_rep_closed_loop_steps_per_s;
  std::vector<double> per_rep_closed_loop_logged_steps_per_s;
  std::vector<double> per_rep_raw_steps_per_s;
  std::vector<double> per_rep_replay_steps_per_s;
};

/// Runs all measurements on `scenario` (its robot, controller, sim and seed; its duration is not
/// used). Throws BenchWalkError if the robot does not walk, std::runtime_error on model errors.
BenchResult run_bench(const runtime::Scenario& scenario, const BenchSettings& settings);

}  // namespace stride::bench
