// Run metrics: accumulated once per control cycle, summarised at the end of a run.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/interfaces.hpp"
#include "core/types.hpp"

namespace stride::runtime {

/// The numbers `summary.json` reports (issue "Walking STRIDE in simulation").
struct Summary {
  bool fell = false;
  double duration_s = 0.0;
  int steps = 0;
  double velocity_desired_mps = 0.0;
  double mean_velocity_mps = 0.0;   ///< boom-axis x displacement / time, last half of the run
  double velocity_error_mps = 0.0;  ///< |mean - v_des| over the same window
  double step_length_mean_m = 0.0;  ///< realised step lengths, last half of the run
  /// desired - actual while walking, per output the controller reports as a telemetry pair
  /// `y_des_<name>` / `y_act_<name>` (in its order; empty if it reports none).
  std::vector<std::pair<std::string, double>> output_rms;
  double ik_error_rms = NAN;  ///< from the telemetry `ik_error` (NaN: the controller has none)
  int ik_failures = -1;       ///< cycles with telemetry `ik_ok` == 0 (-1: no such telemetry)
  double joint_error_rms_rad = 0.0;  ///< q_des - q (measured) while walking
  double energy_J = 0.0;             ///< electrical energy drawn by the motors, sum max(V I, 0)
  double distance_m = 0.0;           ///< |x displacement| over the whole run
  double cot = 0.0;                  ///< energy / (m g distance); NaN when distance is ~0
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;
  long log_records_dropped = -1;  ///< cycles the log ring dropped (-1: the run wrote no logs)
  double peak_torque_Nm = 0.0;
  double voltage_saturation_fraction = 0.0;  ///< share of cycles with some |V| at the limit
  std::uint32_t fault_flags = 0;
  int final_state = 0;  ///< WalkState at the end
  // Windowed over the last half of the run, like mean_velocity_mps:
  double com_velocity_mean_mps = 0.0;  ///< true COM forward velocity
  double com_velocity_std_mps = 0.0;
  double stance_slip_rms_mps = 0.0;  ///< stance-foot contact point forward velocity (walking)
  double power_mean_W = 0.0;         ///< electrical, sum over motors of max(V I, 0)
  double cot_mechanical = 0.0;       ///< positive joint work / (m g distance)
  // A run with a scheduled push (push.start_s finite):
  bool has_push = false;
  double push_start_s = 0.0;
  double push_velocity_error_before_mps = 0.0;  ///< steps in the 3 s before the push
  double push_velocity_error_after_mps = 0.0;   ///< steps in the last 5 s of the run
  double push_step_length_mean_after_m = 0.0;
};

/// What the metrics need to know of the robot and its world (set up once per run).
struct MetricsSetup {
  double total_mass_kg = 0.0;
  double voltage_limit_V = 12.0;
  double control_period_s = 1e-3;
  double gravity_mps2 = 9.81;  ///< the world's, for the costs of transport
};

/// Accumulates per-cycle data as the loop's first sink. No allocation per cycle except amortised
/// step-list growth.
class MetricsAccumulator final : public CycleSink {
 public:
  explicit MetricsAccumulator(const MetricsSetup& setup);
  /// Finds the controller's output pairs and IK telemetry by name.
  void begin(const TelemetryNames& names) override;
  void write(const CycleRecord& record) override;
  /// The summary over every cycle written; `duration_s` is the back-end time of the run. The
  /// push metrics are computed when the last Diagnostics name a push start.
  Summary finish(double duration_s, double wall_time_s) const;

 private:
  struct Sample {
    double t, x;             // time, boom-axis x
    double com_xd, foot_xd;  // true COM and stance-foot forward velocity
    double e_el, e_mech;     // cumulative electrical / positive mechanical energy (J)
    bool walking;
  };
  double mass_kg_, v_limit_V_, dt_s_, gravity_mps2_;
  std::vector<std::string> output_names_;          // <name> of each y_des_/y_act_ pair
  std::vector<std::pair<int, int>> output_index_;  // (desired, actual) telemetry indexes
  int ik_error_index_ = -1, ik_ok_index_ = -1;
  double push_start_s_ = NAN;
  std::vector<Sample> base_x_;  // decimated trajectory of the boom axis, for windowed means
  std::vector<std::pair<double, double>> steps_;  // (time, realised step length)
  int last_steps_ = 0;
  long walking_cycles_ = 0, ik_cycles_ = 0, cycles_ = 0, saturated_cycles_ = 0;
  std::vector<double> out_sq_;
  double ik_sq_ = 0.0, joint_sq_ = 0.0, energy_J_ = 0.0, mech_J_ = 0.0, peak_tau_ = 0.0;
  int ik_failures_ = 0;
  bool fell_ = false;
  std::uint32_t faults_ = 0;
  int final_state_ = 0;
  double v_des_ = 0.0;
  bool have_x0_ = false;
  double x0_ = 0.0, x_last_ = 0.0;
};

}  // namespace stride::runtime
