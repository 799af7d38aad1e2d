// Run metrics: accumulated once per control cycle, summarised at the end of a run, with the run's
// outcome as it happened. docs/metrics.md defines every number, its window and its source.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/interfaces.hpp"
#include "core/types.hpp"
#include "model/robot_description.hpp"
#include "runtime/loop.hpp"

namespace stride::runtime {

/// How a run ended, in the order the metrics decide it: the first of a fall, a dead link and a
/// stop request that happened decides; a run with none of them walked.
enum class Outcome : std::uint8_t {
  kWalked,       ///< it ran until its duration: no fall, no fault, no interruption
  kFell,         ///< the controller fell (or ground truth saw the robot collapse), link up
  kFault,        ///< the link, a peer or a device died: a stop source of kind kFault, or the
                 ///< observation's link_ok false (the hardware's latched fault) at or before
                 ///< the fall it causes
  kInterrupted,  ///< the operator stopped it (Ctrl-C, a closed window)
};
std::string_view name(Outcome outcome);
/// The outcome as the commands print it: its name, in capitals when something went wrong
/// ("walked", "FELL", "FAULT", "interrupted").
std::string_view headline(Outcome outcome);

/// Where a summary value comes from. summary.json writes an estimated value under
/// `<key>_estimated` and null under `<key>`; an absent one as null.
enum class Provenance : std::uint8_t {
  kMeasured,   ///< from measured diagnostics (or the simulation's ground truth)
  kEstimated,  ///< from the motor model, with the measured voltage and joint velocity
  kAbsent,     ///< the back-end measures nothing it could come from
};

/// What became of a run's first injected fault (summary.json `faults`; docs/simulation.md, "Fault
/// injection", defines each verdict).
enum class FaultHandling : std::uint8_t {
  kNotJudged,  ///< no verdict: the fault never started, the run had failed before it, or the run
               ///< ended too soon after it to judge a recovery (null in summary.json)
  kRecovered,  ///< walked to the end, tracking its speed after the fault, never in the safe state
  kSafeState,  ///< every motor damped or braked within kSafeStateDeadline_s of the fault being
               ///< detectable
  kUnhandled,  ///< anything else: a fall, a late safe state, walking on off its speed
};
std::string_view name(FaultHandling handling);

/// The safe state must follow the fault's first effect within this (s).
inline constexpr double kSafeStateDeadline_s = 0.05;
/// "Recovered": the mean boom speed over this long after the fault ended (s), or up to the end
/// of the run if that is sooner but at least kRecoveryWindowMin_s, within kRecoverySpeedBound_mps
/// of the desired speed.
inline constexpr double kRecoveryWindow_s = 10.0;
inline constexpr double kRecoveryWindowMin_s = 2.0;
inline constexpr double kRecoverySpeedBound_mps = 0.05;

/// The first injected fault of a run and the stack's reaction. NaN: never / not measured.
struct FaultTrial {
  int scheduled = 0;  ///< faults the configuration lists
  int injected = 0;   ///< those whose start the run reached
  std::string type;
  double start_s = NAN;
  double end_s = NAN;  ///< +inf: it lasts to the end of the run
  double detectable_s = NAN;
  double detected_s = NAN;  ///< the first of the host, the motor controller and the controller
  std::string detected_by;  ///< "host", "motor_controller", "controller" ("" never)
  std::string reason;       ///< what the detector said
  double safe_state_s = NAN;
  double safe_state_latency_s = NAN;  ///< safe_state_s - detectable_s
  double recovery_window_start_s = NAN, recovery_window_end_s = NAN;
  double recovery_speed_error_mps = NAN;  ///< |mean boom speed over the window - v_des|
  FaultHandling handled = FaultHandling::kNotJudged;
  std::string handled_reason;  ///< one line: why this verdict
};

/// The numbers `summary.json` reports. NaN: not measured (null in summary.json). The window of
/// each family is stated in summary.json's `windows` and in docs/metrics.md.
struct Summary {
  Outcome outcome = Outcome::kWalked;
  std::string outcome_reason;  ///< one line
  bool fell = false;           ///< outcome == kFell
  double duration_s = 0.0;
  int steps = 0;
  double velocity_desired_mps = 0.0;
  // The last half of the run: the first 10 ms sample at or after duration_s / 2 .. the last
  // cycle. Speeds from the boom-axis position.
  double last_half_start_s = NAN, last_half_end_s = NAN;
  double mean_velocity_mps = NAN;   ///< boom-axis displacement / time over the last half
  double velocity_error_mps = NAN;  ///< |mean_velocity_mps - v_des|: the error of the mean speed
  /// Mean over the steps that land in the last half of |v_k - v_des|, v_k a step's mean speed
  /// (boom-axis displacement from the previous touchdown to its own / that time).
  double step_velocity_error_mps = NAN;
  double step_length_mean_m = NAN;  ///< realised step lengths of the same steps
  // Walking cycles of the whole run:
  /// desired - actual, per output the controller reports as a telemetry pair
  /// `y_des_<name>` / `y_act_<name>` (in its order; empty if it reports none).
  std::vector<std::pair<std::string, double>> output_rms;
  double ik_error_rms = NAN;  ///< from the telemetry `ik_error` (NaN: the controller has none)
  int ik_failures = -1;       ///< cycles with telemetry `ik_ok` == 0 (-1: no such telemetry)
  double joint_error_rms_rad = 0.0;  ///< q_des - q (measured)
  // The last half of the run: energy and the distance it moved the robot, one window for all.
  Provenance electrical = Provenance::kAbsent;  ///< of energy_window_J, power_mean_W, cot
  Provenance mechanical = Provenance::kAbsent;  ///< of cot_mechanical, peak_torque_Nm
  double energy_window_J = NAN;    ///< electrical energy drawn, sum over motors of max(V I, 0) dt
  double distance_window_m = NAN;  ///< |boom-axis displacement|
  double power_mean_W = NAN;       ///< energy_window_J / the window's time
  double cot = NAN;                ///< energy_window_J / (m g distance_window_m); NaN below 2 cm
  double cot_mechanical = NAN;     ///< positive joint work / (m g distance_window_m)
  double com_velocity_mean_mps = NAN;  ///< true COM forward velocity, mean over the cycles
  double com_velocity_std_mps = NAN;
  double stance_slip_rms_mps = NAN;  ///< stance-foot contact point forward velocity, walking
  // The whole run:
  double peak_torque_Nm = NAN;
  double voltage_saturation_fraction = NAN;  ///< share of cycles with some |V| at the limit
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;
  long log_records_dropped = -1;  ///< cycles the log ring dropped (-1: the run wrote no logs)
  std::uint32_t fault_flags = 0;
  int final_state = 0;  ///< WalkState at the end
  // A run with a scheduled push (push.start_s finite): per-step errors as above, over the steps
  // that land in the 3 s before the push and those that land in the last 5 s of the run.
  bool has_push = false;
  double push_start_s = 0.0;
  double push_step_velocity_error_before_mps = NAN;
  double push_step_velocity_error_after_mps = NAN;
  double push_step_length_mean_after_m = NAN;
  // A run whose back-end injects faults (a FaultReport with faults scheduled).
  bool has_faults = false;
  FaultTrial faults;
};

/// What follows the headline on the commands' one result line: "" when the run walked, else
/// " (<outcome_reason>)".
std::string outcome_note(const Summary& summary);

/// The commands' one result line, without its end: "<label>: walked after 20.0 s, 57 steps,
/// v = 0.231 m/s (desired 0.200, error 0.031)", with outcome_note() after the duration. A value
/// that rounds to zero prints as 0.000 (never -0.000), and a count of one as "1 step".
std::string result_line(std::string_view label, const Summary& summary);

/// "%.3f" of value_m without a negative zero; "none" for a value that was not measured (NaN).
std::string fixed3(double value);

/// A fault the back-end latched (the hardware's fault(): "serial link lost: ...", the simulated
/// host's FaultReport::host_reason), for the outcome: it names the fault a dead link caused, and
/// makes a run the records show as walked (the fault latched in its last cycle) a fault. A fall or
/// a stop request before it stands.
void attribute_backend_fault(Summary& summary, const LoopResult& loop,
                             const std::string& backend_fault);

/// What the metrics need to know of the robot and its world (set up once per run).
struct MetricsSetup {
  double total_mass_kg = 0.0;
  double voltage_limit_V = 12.0;
  double control_period_s = 1e-3;
  double gravity_mps2 = 9.81;     ///< the world's, for the costs of transport
  model::MotorConstants motor{};  ///< for the estimates where current or torque is not measured
};

/// Accumulates per-cycle data as the loop's first sink. No allocation per cycle except amortised
/// growth of the 100 Hz trace and the step list past their reserve.
class MetricsAccumulator final : public CycleSink {
 public:
  explicit MetricsAccumulator(const MetricsSetup& setup);
  /// Finds the controller's output pairs and IK telemetry by name.
  void begin(const TelemetryNames& names) override;
  void write(const CycleRecord& record) override;
  /// The summary over every cycle written; `duration_s` is the back-end time of the run, `loop`
  /// how the loop ended (for the outcome). The push metrics are computed when the last
  /// Diagnostics name a push start; the fault verdict when `faults` schedules any.
  Summary finish(double duration_s, double wall_time_s, const LoopResult& loop = {},
                 const FaultReport* faults = nullptr) const;

 private:
  // Sums from the first cycle up to and including this one; a window's value is the difference
  // of its two ends, so every cycle in it counts, not only the 100 Hz samples.
  struct Sample {
    double t = 0.0, x = 0.0;          // time, boom-axis x
    double e_el = 0.0, e_mech = 0.0;  // electrical / positive mechanical energy (J)
    double com_xd = 0.0, com_xd_sq = 0.0;
    double slip_sq = 0.0;  // squared stance-foot velocity, walking cycles
    long cycles = 0, walking = 0;
  };
  struct Step {
    double t, x, length;  // touchdown time, boom-axis x then, realised step length
  };
  void fill_summary_windows(Summary& s, double duration_s) const;
  void fill_outcome(Summary& s, const LoopResult& loop) const;
  void fill_faults(Summary& s, const FaultReport& report) const;
  /// Boom-axis speed (m/s) from the first sample at or after from_s to the last at or before
  /// to_s (the last cycle when to_s is past it); NaN without two distinct samples.
  double mean_speed(double from_s, double to_s) const;

  double mass_kg_, v_limit_V_, dt_s_, gravity_mps2_;
  model::MotorConstants motor_;
  std::vector<std::string> output_names_;          // <name> of each y_des_/y_act_ pair
  std::vector<std::pair<int, int>> output_index_;  // (desired, actual) telemetry indexes
  int ik_error_index_ = -1, ik_ok_index_ = -1;
  double push_start_s_ = NAN;
  std::vector<Sample> trace_;  // every 10 ms, for the windows
  Sample now_;                 // the sums up to the last cycle with diagnostics
  std::vector<Step> steps_;
  int last_steps_ = 0;
  long walking_cycles_ = 0, diag_cycles_ = 0, saturated_cycles_ = 0;
  std::vector<double> out_sq_;
  double ik_sq_ = 0.0, joint_sq_ = 0.0, peak_tau_ = 0.0;
  int ik_failures_ = 0;
  std::uint32_t faults_ = 0;
  int final_state_ = 0;
  double v_des_ = 0.0;
  bool have_diag_ = false;
  DiagnosticFields fields_{};  // as the first Diagnostics declared them
  Provenance electrical_ = Provenance::kAbsent, mechanical_ = Provenance::kAbsent;
  // What happened first (NaN: never): the controller's fall, ground truth's collapse, an
  // observation with link_ok false.
  double fell_at_s_ = NAN, collapsed_at_s_ = NAN, link_down_at_s_ = NAN;
  std::uint32_t fall_fault_flags_ = 0;
};

}  // namespace stride::runtime
