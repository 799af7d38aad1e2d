// The seams of stride: a robot back-end (simulation, hardware, remote), a controller, and the
// sinks that receive every cycle. One loop (runtime::run_lockstep) drives them:
//   obs = backend.read(); cmd = controller.update(obs); sinks <- record; backend.write(cmd).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "core/types.hpp"

namespace stride {

/// How a back-end knows a group of Diagnostics fields.
enum class DiagnosticSource : std::uint8_t {
  kMeasured,  ///< measured by the hardware, or the simulation's ground truth
  kAbsent,    ///< not filled: the fields stay at their defaults and mean nothing
};

/// Which Diagnostics fields a back-end fills; fixed for the back-end's lifetime. The simulation
/// fills them all (the default). The metrics write null for what is absent rather than a
/// default zero that looks measured, and estimate what they can from the motor model.
struct DiagnosticFields {
  DiagnosticSource boom = DiagnosticSource::kMeasured;     ///< base_x_m, base_xd_mps
  DiagnosticSource base_z = DiagnosticSource::kMeasured;   ///< base_z_m
  DiagnosticSource pitch = DiagnosticSource::kMeasured;    ///< pitch_rad
  DiagnosticSource com = DiagnosticSource::kMeasured;      ///< com_x_m, com_z_m, com_xd_mps
  DiagnosticSource joints = DiagnosticSource::kMeasured;   ///< q_rad, qd_radps
  DiagnosticSource voltage = DiagnosticSource::kMeasured;  ///< voltage_V
  DiagnosticSource current = DiagnosticSource::kMeasured;  ///< current_A
  DiagnosticSource torque = DiagnosticSource::kMeasured;   ///< torque_Nm
  DiagnosticSource feet = DiagnosticSource::kMeasured;     ///< foot_force_N, foot_x_m, foot_xd_mps
  DiagnosticSource push = DiagnosticSource::kMeasured;     ///< push_request_N, push_force_N, start
  DiagnosticSource servo_flags = DiagnosticSource::kMeasured;
  DiagnosticSource collapsed = DiagnosticSource::kMeasured;
};

/// What a back-end knows beyond the Observation about the robot and the world it is in: ground
/// truth in simulation, motor electrical state where the hardware reports it. Used for metrics
/// and logs, never by a controller. Back-end-specific extras (the simulated terrain, the
/// propellers' DShot values) are that back-end's telemetry, not fields here. `fields` says
/// which of the others the back-end fills.
struct Diagnostics {
  double base_x_m = 0.0;  ///< boom pitch-axis position along the track
  double base_z_m = 0.0;
  double base_xd_mps = 0.0;
  double pitch_rad = 0.0;
  double com_x_m = 0.0;  ///< whole-robot COM
  double com_z_m = 0.0;
  double com_xd_mps = 0.0;
  JointArray q_rad{};  ///< true joint angles
  JointArray qd_radps{};
  JointArray torque_Nm{};  ///< motor torque at the joint (from the motor law)
  JointArray voltage_V{};  ///< applied terminal voltage
  JointArray current_A{};
  std::array<double, 2> foot_force_N{};  ///< normal contact force per foot (Side index)
  std::array<double, 2> foot_x_m{};      ///< foot contact point x per foot
  std::array<double, 2>
      foot_xd_mps{};  ///< velocity of the foot's material point at the contact (slip)
  std::array<double, 2> push_request_N{};  ///< scheduled disturbance force (x, z)
  std::array<double, 2> push_force_N{};    ///< disturbance force applied to the robot (x, z)
  double push_start_s = NAN;               ///< start of the first scheduled push (NaN: none)
  std::uint32_t servo_flags = 0;           ///< OR of the joint servos' flags this cycle
  bool collapsed = false;                  ///< ground truth says the robot is down
  DiagnosticFields fields;                 ///< which of the above this back-end fills
};

/// The most values one component (a controller, a back-end) may report as telemetry.
inline constexpr int kMaxTelemetry = 48;

/// A component's own per-cycle values beyond the core structs (the H-LIP state of one controller,
/// the terrain under the feet of the simulation): names fixed for the component's lifetime, in
/// snake_case with a unit suffix ("hlip_p_m"), values refreshed every cycle in the same order.
/// Logs and metrics discover them; core knows no component's fields. At most kMaxTelemetry.
class TelemetrySource {
 public:
  virtual ~TelemetrySource() = default;
  virtual std::span<const std::string_view> telemetry_names() const { return {}; }
  /// This cycle's values, one per name.
  virtual std::span<const double> telemetry() const { return {}; }
};

/// The faults a back-end injected into its own run (the simulation's `sim.faults`) and what the
/// stack below the controller made of the first of them: ground truth for the metrics' fault
/// verdict (summary.json `faults`, docs/simulation.md "Fault injection"). Times are back-end
/// seconds; NaN: never. Only the back-end's own detectors are here: the controller's reaction is
/// in its ControllerState, which the metrics see.
struct FaultReport {
  int scheduled = 0;      ///< faults the run's configuration lists
  int injected = 0;       ///< of them, those whose start the run reached
  std::string_view type;  ///< the first fault's type (static text, e.g. "imu_nan"; "" none)
  double start_s = NAN;   ///< its configured start
  /// When it stopped acting: start_s for a one-off (a glitch), +inf for one that lasts to the end.
  double end_s = NAN;
  /// The first time it changed what the host or the motor controller received (a sample, a count,
  /// a line level, a missing or late command frame); NaN: it never did.
  double detectable_s = NAN;
  double host_detected_s = NAN;      ///< the host latched a fault (link_ok false from here on)
  double firmware_detected_s = NAN;  ///< the motor controller latched one (its command watchdog)
  /// The first time at or after start_s that no motor was driven by an active command (damped,
  /// braked or disabled) after some had been, or after a fault was latched.
  double safe_state_s = NAN;
  std::string host_reason;      ///< the host's fault, one line ("" : none)
  std::string firmware_reason;  ///< the motor controller's fault ("" : none)
};

/// A robot the loop can drive. In simulation write() advances physics by one control period
/// (lockstep); on hardware it sends the command and the loop's pacer holds the cycle.
class Backend : public TelemetrySource {
 public:
  /// Gets ready before the first read() (connects, handshakes); throws with the reason. The
  /// motors are never enabled by start().
  virtual void start() {}
  /// The latest measurements, as the hardware reports them.
  virtual Observation read() = 0;
  /// Hands a command to the joint servos (which run below the controller, at their own rate).
  virtual void write(const JointCommand& command) = 0;
  /// Puts the motors into their safe state (damping); must never throw. Every run ends with it.
  virtual void stop() noexcept = 0;
  /// Ground truth / electrical state for metrics, or nullptr if the back-end has none.
  virtual const Diagnostics* diagnostics() const { return nullptr; }
  /// The faults this back-end injects and its own detectors' record of them (read after the
  /// run), or nullptr if it injects none by design (the real robot).
  virtual const FaultReport* fault_report() const { return nullptr; }
};

/// Named states of a walking controller's state machine (logged as integers, see name()).
enum class WalkState : std::uint8_t {
  kHold = 0,       ///< held in the air (boom hand or operator): posture only
  kTouchdown = 1,  ///< feet on the ground, standing in double support before the first step
  kWalking = 2,    ///< stepping
  kStopped = 3,    ///< stop requested: standing, no more steps
  kFallen = 4,     ///< a safety check tripped: motors in damping (safe state), latched
};
constexpr std::string_view name(WalkState s) {
  constexpr std::array<std::string_view, 5> kNames = {"hold", "touchdown", "walking", "stopped",
                                                      "fallen"};
  return kNames[static_cast<int>(s)];
}

/// What every walking controller reports each cycle. Plain data, fixed size. Anything a
/// particular controller knows beyond this (its model's state, its outputs, its solver's
/// residual) is its telemetry.
struct ControllerState {
  WalkState walk_state = WalkState::kHold;
  Side stance = Side::kRight;
  int steps = 0;              ///< completed steps (stance switches while walking)
  double phase_time_s = 0.0;  ///< time since the current step began
  double velocity_desired_mps = 0.0;
  double velocity_command_mps = 0.0;  ///< speed the step planner uses (after ramps, corrections)
  double last_step_length_m = 0.0;    ///< step length at the last touchdown, as measured
  std::uint32_t fault_flags = 0;      ///< why kFallen was entered (controller-specific bits)
};

/// ControllerState::fault_flags bit every controller may set, the others being its own: its code
/// failed (an exception in a Python controller), so it went to its safe state. The run's
/// outcome is then "fault", not "fell": the robot did not fall, the controller died.
inline constexpr std::uint32_t kFaultControllerFailed = 1u << 31;

/// A controller: pure function of observations and its own state; owns no clock or thread.
class Controller : public TelemetrySource {
 public:
  /// Called once before the first update with the first observation.
  virtual void reset(const Observation& first) = 0;
  /// One control tick. Must not allocate or throw.
  virtual JointCommand update(const Observation& obs) = 0;
  /// Asks the controller to stop walking at the next safe point.
  virtual void request_stop() = 0;
  virtual const ControllerState& state() const = 0;
  /// The operator's desired forward speed (the viewer's keys, a joystick), for controllers that
  /// take one; it takes effect when the controller sees fit (the next step, through its ramp).
  virtual double velocity_desired_mps() const { return 0.0; }
  virtual void set_velocity_desired(double /*v_mps*/) {}
  /// The command of the controller's safe state, for whoever must stop a run at once on its
  /// behalf (a controller node whose robot went silent). Default: motors disabled (coasting).
  virtual JointCommand safe_command() const { return {}; }
};

/// Everything one control cycle saw and did, by value (a writer thread may hold it later).
struct CycleRecord {
  Observation obs;
  JointCommand cmd;
  ControllerState state;
  Diagnostics diag;
  bool has_diag = false;  ///< the back-end has Diagnostics (diag is all-default otherwise)
  int controller_count = 0;
  int backend_count = 0;
  std::array<double, kMaxTelemetry> controller_telemetry{};
  std::array<double, kMaxTelemetry> backend_telemetry{};

  const Diagnostics* diagnostics() const { return has_diag ? &diag : nullptr; }
  std::span<const double> controller_values() const {
    return {controller_telemetry.data(), static_cast<std::size_t>(controller_count)};
  }
  std::span<const double> backend_values() const {
    return {backend_telemetry.data(), static_cast<std::size_t>(backend_count)};
  }
};

/// The names of a run's telemetry values, fixed before its first cycle.
struct TelemetryNames {
  std::span<const std::string_view> controller;
  std::span<const std::string_view> backend;
};

/// A per-cycle sink (metrics, CSV, MCAP, a live bus publisher, a video recorder, a window).
class CycleSink {
 public:
  virtual ~CycleSink() = default;
  /// Once before the first cycle.
  virtual void begin(const TelemetryNames& /*names*/) {}
  /// Once per control cycle. Must not allocate or throw in steady state.
  virtual void write(const CycleRecord& record) = 0;
  /// Once after the last cycle (files are finished here; may throw on a write error).
  virtual void end() {}
};

/// Who asked a run to stop: the operator (Ctrl-C, a closed window), or a fault (a peer gone
/// silent, a device error). A run's outcome follows it: "interrupted" or "fault".
enum class StopKind : std::uint8_t { kOperator, kFault };

/// Something the loop asks, once per cycle, whether the run should end now (Ctrl-C, a window
/// closed, a peer gone silent). The loop then stops the back-end: a request, not an exception.
class StopSource {
 public:
  virtual ~StopSource() = default;
  virtual bool stop_requested() const noexcept = 0;
  /// Asked once stop_requested() is true.
  virtual StopKind stop_kind() const noexcept { return StopKind::kOperator; }
  /// Why, in one line for the operator and summary.json ("" : nothing beyond the kind). Valid
  /// while the source lives and its state does not change.
  virtual std::string_view stop_reason() const noexcept { return {}; }
};

/// Holds each cycle until it is due: nothing in lockstep simulation, a real-time clock on
/// hardware, a window's pause and slow motion in the viewer.
class Pacer {
 public:
  virtual ~Pacer() = default;
  /// The loop starts now (before its first read()).
  virtual void start() noexcept = 0;
  /// Blocks until the cycle that begins `due_s` after start() may begin.
  virtual void wait(double due_s) noexcept = 0;
};

}  // namespace stride
