// The H-LIP walking controller of paper §IV: state estimation from what the hardware measures,
// a named walking state machine, the H-LIP stepping controller (P1/P2, deadbeat/LQR, optional
// adaptive S2S and step-to-step speed integrator), Bezier output trajectories, Newton-Raphson IK,
// and PD + least-squares gravity compensation as the JointCommand for the servos below.
#pragma once

#include <array>
#include <optional>

#include "config/config.hpp"
#include "control/adaptive_s2s.hpp"
#include "control/armature_feedforward.hpp"
#include "control/bezier.hpp"
#include "control/gravity_compensation.hpp"
#include "control/hlip.hpp"
#include "control/ik.hpp"
#include "control/lip_estimator.hpp"
#include "control/touchdown.hpp"
#include "control/walker_telemetry.hpp"
#include "core/interfaces.hpp"
#include "model/planar_model.hpp"
#include "model/robot_description.hpp"

namespace stride::control {

enum class Orbit { kP1, kP2 };
enum class GainType { kDeadbeat, kLqr };

/// Every tunable number of the walking controller (config/controller/*.yaml).
struct WalkingParams {
  double rate_hz = 1000.0;
  HlipParams hlip;
  Orbit orbit = Orbit::kP1;
  /// P2: the left-stance step is (1 + a) v T and the right-stance one (1 - a) v T, so the two
  /// differ at every nonzero speed and shrink together in a ramp or a stop.
  double p2_step_asymmetry = 0.0;
  GainType gain = GainType::kDeadbeat;
  Eigen::Matrix2d lqr_q = Eigen::Matrix2d::Identity();
  double lqr_r = 1.0;
  double velocity_desired_mps = 0.2;
  double velocity_ramp_mps2 = 0.5;  ///< desired speed ramps from 0 at the first step
  double step_length_max_m = 0.25;  ///< |u| clamp
  /// Once-per-step integral of the speed error; the step's speed is the mean boom-IMU forward
  /// speed over it (contact-point step lengths miss the rolling of the curved feet).
  bool velocity_integrator = false;
  double velocity_integrator_gain = 0.3;  ///< fraction of the step's speed error added per step
  double velocity_integrator_limit_mps = 0.15;
  /// Once-per-step integral of the step's own command: the speed the step commanded, its
  /// length over its period, against the desired speed. It measures nothing (no boom, no
  /// estimate): it holds the mean commanded step at v T where the S2S feedback settles off it.
  bool step_integrator = false;
  double step_integrator_gain = 0.3;  ///< fraction of the step's command error added per step
  double step_integrator_limit_mps = 0.15;
  bool adaptive = false;        ///< adaptive S2S (paper eq. 2-3)
  double adaptive_gamma = 0.4;  ///< Gamma = gamma I
  double adaptive_max_abs_param = 100.0;
  /// The push observer (estimator.estimate_disturbance, adaptive only) corrects its estimate only
  /// in this window of the step's phase t / t_ssp: the impact's jumps are no push.
  std::array<double, 2> push_observer_phase = {0.0, 10.0};
  GaitParams gait;
  double pitch_desired_rad = 0.0;
  TouchdownParams
      touchdown;  ///< switch, blocked-foot and timeout touchdown (control/touchdown.hpp)
  double late_descent_mps = 0.2;  ///< swing target keeps descending after t_ssp
  /// Step-time adaptation: when the step law asks for more than step_time_adapt_above_m at the
  /// nominal t_ssp, the step in progress ends earlier (no earlier than step_time_min_s), at the
  /// latest time whose predicted step is within it: the capture point runs away as e^(omega t),
  /// so landing sooner needs a shorter step.
  bool step_time_adaptation = false;
  double step_time_min_s = 0.18;
  double step_time_adapt_above_m = 0.2;
  IkParams ik;
  bool lip_estimator = true;     ///< Kalman-filter [p, v] with the LIP (else kinematic)
  LipEstimatorParams estimator;  ///< (lambda and dt are filled from hlip and rate_hz)
  /// The H-LIP velocity state: the COM's velocity relative to the stance contact point, or the
  /// angular momentum about it over m z0 (the ALIP's state; legs' and impacts' effects included).
  bool velocity_from_angular_momentum = false;
  JointArray kp{};  ///< joint PD gains (JointIndex order)
  JointArray kd{};
  double damping_kd_Nms_per_rad = 1.0;  ///< kd of the safe (damping) state
  bool gravity_compensation = true;
  /// Feed forward the reflected rotor inertia's torque, J_r N^2 q̈_des, at every joint.
  bool armature_feedforward = true;
  double settle_s = 0.3;  ///< standing time between touchdown and the weight shift
  /// Before the first step the COM moves, on both feet and in this time, from between the feet
  /// to start_com_offset_m from the first stance foot and comes to rest; the first step then
  /// starts at rest over its foot (standing behind it instead stepped backwards).
  double weight_shift_s = 1.0;
  double start_com_offset_m = 0.0;
  double start_trigger_m = 0.005;  ///< first step when the measured COM is this close to the end
  double stop_speed_mps = 0.1;     ///< after a stop request: |v| at touchdown to stand still
  Side first_stance = Side::kRight;
  double hold_foot_spacing_m = 0.0;  ///< in hold/standing: swing foot x rel. stance foot
  double pitch_limit_rad = 0.7;
  double com_height_min_m = 0.2;
  int ik_failures_max = 50;  ///< consecutive failed IK solves before "fallen"
  /// A failed IK solve whose best iterate is within this of the targets (max |y - y_des|, m /
  /// rad) is commanded and not counted towards ik_failures_max: it is the nearest pose the legs
  /// reach, e.g. a step the leg is too short for. 0: every failure counts.
  double ik_fallback_error = 0.0;
};

/// Reads and validates `controller` (file, key and range in every error).
WalkingParams parse_walking_params(const config::Section& controller);

/// The touchdown rules' keys (touchdown_min_phase, step_timeout_phase,
/// touchdown_switch_height_max_m, touchdown_blocked_margin_m) of a controller's section: one
/// parser for every walker that uses TouchdownDetector.
TouchdownParams parse_touchdown_params(const config::Section& section);

/// Fault bits of ControllerState::fault_flags.
enum WalkFault : std::uint32_t {
  kFaultPitch = 1u << 0,        ///< |pitch| beyond pitch_limit_rad
  kFaultComLow = 1u << 1,       ///< COM below com_height_min_m over the stance foot
  kFaultIk = 1u << 2,           ///< ik_failures_max consecutive IK failures
  kFaultObservation = 1u << 3,  ///< non-finite measurement or lost link
};

/// A correction of the step the H-LIP plans, from outside the controller (a learned residual
/// policy, `stride.envs.StrideWalk(action="step_residual")`): zero is the paper's controller.
struct StepResidual {
  double step_length_m = 0.0;  ///< added to the planned step length, before its clamp
  double step_time_s = 0.0;    ///< added to the nominal step duration at the next step's start
};

class WalkingController final : public Controller {
 public:
  /// Throws std::invalid_argument / ConfigError for inconsistent parameters.
  WalkingController(const model::RobotDescription& robot, const WalkingParams& params);

  void reset(const Observation& first) override;
  JointCommand update(const Observation& obs) override;
  void request_stop() override { stop_requested_ = true; }
  const ControllerState& state() const override { return state_; }
  std::span<const std::string_view> telemetry_names() const override {
    return kWalkerTelemetryNames;
  }
  std::span<const double> telemetry() const override { return telemetry_.span(); }
  const WalkerTelemetry& walker_telemetry() const { return telemetry_; }

  /// Changes the desired speed (takes effect at the next step, through the ramp).
  void set_velocity_desired(double v_mps) override { params_.velocity_desired_mps = v_mps; }
  double velocity_desired_mps() const override { return params_.velocity_desired_mps; }
  /// Damping with the safe state's kd (what fall() commands).
  JointCommand safe_command() const override {
    JointCommand c;
    c.mode = JointMode::kDamping;
    c.kd_Nms_per_rad.fill(params_.damping_kd_Nms_per_rad);
    return c;
  }
  const WalkingParams& params() const { return params_; }
  const AdaptiveS2S& adaptive_estimator() const { return *adaptive_; }
  double velocity_correction_mps() const { return v_correction_; }
  /// Holds `r` from now on (until changed or reset()). Non-finite values count as zero.
  void set_step_residual(const StepResidual& r);
  const StepResidual& step_residual() const { return residual_; }
  /// Steps the step-time adaptation has shortened since reset().
  int shortened_steps() const { return shortened_steps_; }

 private:
  void estimate(const Observation& obs);
  void begin_step(double t, Side stance);
  void plan_step_targets();
  JointCommand track(const Output5& y_des, const Output5& yd_des, bool right_contact,
                     bool left_contact);
  JointCommand fall(std::uint32_t fault);
  /// The step law's step for the (shifted) state x_now at t_phase when the SSP lasts t_end.
  double planned_step(const Eigen::Vector2d& x_now, double t_phase, double t_end,
                      Eigen::Vector2d& x_pred) const;
  /// Kinematic H-LIP state [p, v] of the current stance from the measurement.
  /// The H-LIP state [p, v] measured from the kinematics (see estimator.velocity), and the
  /// centroidal share c of v (0 for the COM velocity), the estimator's input.
  struct KinematicHlip {
    Eigen::Vector2d x = Eigen::Vector2d::Zero();
    double centroidal_mps = 0.0;
  };
  KinematicHlip kinematic_hlip_state() const;
  /// Standing: whether the weight shift has brought the measured COM x (p_m) to the start.
  bool shift_done(double p_m) const;
  /// Once per step: v_correction_ += gain (v_cmd_ - v_step), clamped to +-limit_mps (the velocity
  /// and the step integrator; only one is enabled).
  double nominal_step_duration() const;
  void integrate_speed_correction(double v_step, double gain, double limit_mps);

  model::RobotDescription robot_;
  model::PlanarModel model_;
  WalkingParams params_;
  HlipModel hlip_;
  Eigen::RowVector2d gain_nominal_;
  std::optional<AdaptiveS2S> adaptive_;
  LipStateEstimator estimator_;

  // Workspaces (no allocation per tick).
  model::ModelData data_;
  model::ModelData ik_work_;
  model::Vector7 q_ = model::Vector7::Zero(), qd_ = model::Vector7::Zero();
  model::Vector7 ik_seed_ = model::Vector7::Zero();
  bool have_ik_seed_ = false;
  ArmatureFeedforward armature_ff_;
  int ik_failures_ = 0;

  ControllerState state_;
  WalkerTelemetry telemetry_;
  bool stop_requested_ = false;
  double t_ = 0.0;
  double t_state_start_ = 0.0;  // when the current walk state began
  double t_step_start_ = 0.0;
  double t_step_end_ = 0.0;  // planned SSP duration of the step in progress (step-time adaptation)
  double v_cmd_ = 0.0;       // ramped desired speed used by the current step
  double v_correction_ = 0.0;  // speed-integrator output
  StepResidual residual_;
  double boom_speed_sum_ = 0.0;  // boom-IMU forward speed summed over the step in progress
  long boom_speed_count_ = 0;
  // Per-step constants.
  double x_sw_plus_ = 0.0, z_sw_plus_ = 0.0, z_com_plus_ = 0.0;
  double u_star_ = 0.0;
  Eigen::Vector2d x_star_ = Eigen::Vector2d::Zero();
  Eigen::RowVector2d gain_ = Eigen::RowVector2d::Zero();
  // Adaptive S2S bookkeeping: the previous pre-impact state and commanded step.
  bool have_prev_impact_ = false;
  Eigen::Vector2d x_prev_impact_ = Eigen::Vector2d::Zero();
  double u_prev_impact_ = 0.0;
  double u_commanded_ = 0.0;  // the step planned at the last tick (the adaptation's input)
  int shortened_steps_ = 0;   // steps ended early by the step-time adaptation (for the tests)
  TouchdownDetector touchdown_;
  double swing_z_target_ = 0.0;  // the swing height asked for at the last walking tick
  // Standing after a stop: the feet stay where they landed, the COM between them.
  double stopped_swing_x_ = 0.0;
  bool stop_step_ = false;  // the step in progress is the last one, to the standing spacing
};

}  // namespace stride::control
