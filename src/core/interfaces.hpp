// The two seams of stride: a robot back-end (simulation, hardware, remote) and a controller.
// The runtime loop is: obs = backend.read(); cmd = controller.update(obs); backend.write(cmd).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "core/types.hpp"

namespace stride {

/// What a back-end knows beyond the Observation: ground truth in simulation, motor electrical
/// state where the hardware reports it. Used for metrics and logs, never by a controller.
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
  std::array<int, 2> terrain_under_foot{-1, -1};  ///< terrain material index (-1 rigid floor)
  std::array<double, 2> push_request_N{};         ///< scheduled disturbance force (x, z)
  std::array<double, 2> push_force_N{};           ///< propeller force applied to the robot (x, z)
  std::array<int, 2> push_throttle{};             ///< DShot throttle sent to each propeller (x, z)
  std::uint32_t servo_flags = 0;                  ///< OR of the joint servos' flags this cycle
  bool collapsed = false;                         ///< ground truth says the robot is down
};

/// A robot the loop can drive. In simulation write() advances physics by one control period
/// (lockstep); on hardware it sends the command and the loop's clock paces the cycle.
class Backend {
 public:
  virtual ~Backend() = default;
  /// The latest measurements, as the hardware reports them.
  virtual Observation read() = 0;
  /// Hands a command to the joint servos (which run below the controller, at their own rate).
  virtual void write(const JointCommand& command) = 0;
  /// Puts the motors into their safe state (damping); must never throw.
  virtual void stop() noexcept = 0;
  /// Ground truth / electrical state for metrics, or nullptr if the back-end has none.
  virtual const Diagnostics* diagnostics() const { return nullptr; }
};

/// Named states of the walking state machine (logged as integers, see name()).
enum class WalkState : std::uint8_t {
  kHold = 0,       ///< held in the air (boom hand or operator): posture only
  kTouchdown = 1,  ///< feet on the ground, standing in double support before the first step
  kWalking = 2,    ///< stepping under the H-LIP stepping controller
  kStopped = 3,    ///< stop requested: standing, no more steps
  kFallen = 4,     ///< a safety check tripped: motors in damping (safe state), latched
};
constexpr std::string_view name(WalkState s) {
  constexpr std::array<std::string_view, 5> kNames = {"hold", "touchdown", "walking", "stopped",
                                                      "fallen"};
  return kNames[static_cast<int>(s)];
}

/// Controller outputs in the order of the paper's output vector (eq. 4) plus the IK's COM x.
enum OutputIndex : int { kComX = 0, kComZ = 1, kSwingX = 2, kSwingZ = 3, kPitch = 4 };
inline constexpr int kNumOutputs = 5;
inline constexpr std::array<std::string_view, kNumOutputs> kOutputNames = {
    "com_x", "com_z", "swing_x", "swing_z", "pitch"};

/// Everything a controller wants logged each cycle. Plain data, fixed size.
struct ControllerState {
  WalkState walk_state = WalkState::kHold;
  Side stance = Side::kRight;
  int steps = 0;              ///< completed steps (stance switches while walking)
  double phase_time_s = 0.0;  ///< time since the current step began
  double velocity_desired_mps = 0.0;
  double velocity_command_mps = 0.0;  ///< speed the step planner uses: ramp + speed integrator
  std::array<double, kNumOutputs> output_desired{};  ///< stance-foot-relative, m / rad
  std::array<double, kNumOutputs> output_actual{};
  double hlip_p_m = 0.0;       ///< COM x relative to the stance foot (measured)
  double hlip_v_mps = 0.0;     ///< COM x velocity relative to the stance foot (measured)
  double hlip_p_pred_m = 0.0;  ///< predicted pre-impact p of the step in progress
  double hlip_v_pred_mps = 0.0;
  double step_length_m = 0.0;       ///< step length commanded for the step in progress
  double last_step_length_m = 0.0;  ///< step length realised at the last touchdown
  double ik_error = 0.0;            ///< residual norm of the last IK solve (m / rad)
  int ik_iterations = 0;
  bool ik_ok = true;
  JointArray q_des_rad{};
  JointArray qd_des_radps{};
  JointArray tau_ff_Nm{};
  std::uint32_t fault_flags = 0;  ///< why kFallen was entered (controller-specific bits)
};

/// A controller: pure function of observations and its own state; owns no clock or thread.
class Controller {
 public:
  virtual ~Controller() = default;
  /// Called once before the first update with the first observation.
  virtual void reset(const Observation& first) = 0;
  /// One control tick. Must not allocate or throw.
  virtual JointCommand update(const Observation& obs) = 0;
  /// Asks the controller to stop walking at the next safe point.
  virtual void request_stop() = 0;
  virtual const ControllerState& state() const = 0;
};

/// A per-cycle record sink (CSV, MCAP, a live bus publisher). The loop calls write() once per
/// control cycle with what that cycle saw and did; it must not allocate or throw in steady state.
class CycleLog {
 public:
  virtual ~CycleLog() = default;
  /// `diag` is null on back-ends without ground truth.
  virtual void write(const Observation& obs, const JointCommand& cmd, const ControllerState& st,
                     const Diagnostics* diag) = 0;
};

}  // namespace stride
