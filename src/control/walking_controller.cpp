#include "control/walking_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stride::control {
namespace {

bool finite(const Observation& o) {
  for (int j = 0; j < kNumJoints; ++j) {
    if (!std::isfinite(o.joint_position_rad[j]) || !std::isfinite(o.joint_velocity_radps[j])) {
      return false;
    }
  }
  return std::isfinite(o.time_s) && std::isfinite(o.pelvis_pitch_rad) &&
         std::isfinite(o.pelvis_pitch_rate_radps) && std::isfinite(o.boom_forward_speed_mps);
}

bool contact_of(const Observation& o, Side s) {
  return s == Side::kRight ? o.contact_right : o.contact_left;
}

// Fills what the config left to the robot's kinematics (foot_roll_ratio: auto).
WalkingParams with_derived_values(const model::RobotDescription& robot,
                                  const model::PlanarModel& model, WalkingParams p) {
  if (std::isnan(p.hlip.foot_roll_ratio)) {
    Output5 stand;
    stand << 0.0, p.hlip.z0_m, p.hold_foot_spacing_m, 0.0, p.pitch_desired_rad;
    const auto rho = foot_roll_ratio(model, robot, p.first_stance, stand);
    if (!rho || !(*rho >= 0.0)) {
      throw std::invalid_argument(
          "controller.hlip.foot_roll_ratio: auto, but the standing pose (COM over the stance foot "
          "at z0) gives no roll ratio >= 0; set a number");
    }
    p.hlip.foot_roll_ratio = *rho;
  }
  return p;
}

Eigen::RowVector2d nominal_gain(const HlipModel& m, const WalkingParams& p) {
  if (p.gain == GainType::kLqr) {
    const LqrResult r = lqr_gain(m.A, m.B, p.lqr_q, p.lqr_r);
    if (r.status != LqrStatus::kConverged) {
      throw std::invalid_argument("controller.hlip: LQR Riccati iteration did not converge");
    }
    return r.K;
  }
  const auto k = deadbeat_gain(m.A, m.B);
  if (!k) throw std::invalid_argument("controller.hlip: H-LIP (A, B) is not controllable");
  return *k;
}

}  // namespace

WalkingController::WalkingController(const model::RobotDescription& robot,
                                     const WalkingParams& params)
    : robot_(robot),
      model_(model::make_planar_model(robot, params.hlip.gravity_mps2)),
      params_(with_derived_values(robot, model_, params)),
      hlip_(make_hlip_model(params_.hlip)),
      gain_nominal_(nominal_gain(hlip_, params_)),
      estimator_([&] {
        LipEstimatorParams e = params.estimator;
        e.lambda_per_s = hlip_.lambda_per_s;
        e.foot_roll_ratio = params_.hlip.foot_roll_ratio;
        e.dt_s = 1.0 / params.rate_hz;
        // The push observer belongs to the adaptive variant (the fixed H-LIP is the paper's).
        e.estimate_disturbance = params.adaptive && params.estimator.estimate_disturbance;
        return e;
      }()),
      armature_ff_(params_.armature_feedforward ? robot.joint_armature_kgm2() : 0.0,
                   params_.rate_hz) {
  validate_gait_params(params_.gait);
  if (params_.adaptive) {
    AdaptiveS2SParams ap;
    ap.gamma = params_.adaptive_gamma * Eigen::Matrix4d::Identity();
    ap.max_abs_param = params_.adaptive_max_abs_param;
    adaptive_.emplace(hlip_, ap);
  } else {
    adaptive_.emplace(hlip_);  // kept for logging/inspection, never used to plan
  }
}

void WalkingController::reset(const Observation& first) {
  state_ = ControllerState{};
  state_.walk_state = WalkState::kHold;
  state_.stance = params_.first_stance;
  stop_requested_ = false;
  stop_step_ = false;
  have_ik_seed_ = false;
  ik_failures_ = 0;
  v_cmd_ = 0.0;
  v_correction_ = 0.0;
  have_prev_impact_ = false;
  shortened_steps_ = 0;
  t_step_end_ = params_.hlip.t_ssp_s;
  residual_ = {};
  adaptive_->reset();
  t_ = first.time_s;
  t_state_start_ = first.time_s;
  t_step_start_ = first.time_s;
}

void WalkingController::estimate(const Observation& obs) {
  // Base x and z drop out of every stance-relative quantity; the boom speed is kept for logs.
  q_.setZero();
  qd_.setZero();
  q_[model::kDofPitch] = obs.pelvis_pitch_rad;
  qd_[model::kDofX] = obs.boom_forward_speed_mps;
  qd_[model::kDofPitch] = obs.pelvis_pitch_rate_radps;
  for (int j = 0; j < kNumJoints; ++j) {
    q_[model::dof_of_joint(j)] = obs.joint_position_rad[j];
    qd_[model::dof_of_joint(j)] = obs.joint_velocity_radps[j];
  }
  model::compute_jacobians(model_, q_, qd_, data_);
}

WalkingController::KinematicHlip WalkingController::kinematic_hlip_state() const {
  const auto rel = model::com_relative_to_foot(data_, state_.stance);
  KinematicHlip k;
  if (params_.velocity_from_angular_momentum) {
    // Centroidal angular momentum: about the contact point minus the COM's orbital share (both
    // from velocities relative to the contact point, so the reference point's motion cancels).
    const double l_contact = model::angular_momentum_about_foot(model_, data_, state_.stance);
    const double orbital = model_.total_mass_kg * (rel.position_m.y() * rel.velocity_mps.x() -
                                                   rel.position_m.x() * rel.velocity_mps.y());
    k.centroidal_mps = (l_contact - orbital) / (model_.total_mass_kg * params_.hlip.z0_m);
  }
  k.x = {rel.position_m.x(),
         (1.0 + params_.hlip.foot_roll_ratio) * rel.velocity_mps.x() + k.centroidal_mps};
  return k;
}

void WalkingController::begin_step(double t, Side stance) {
  state_.stance = stance;
  armature_ff_.restart();  // the legs swap roles: the joint targets jump
  boom_speed_sum_ = 0.0;
  boom_speed_count_ = 0;
  t_step_start_ = t;
  t_step_end_ = nominal_step_duration();
  const Eigen::Vector2d swing = model::foot_relative_to_foot(data_, other(stance), stance);
  x_sw_plus_ = swing.x();
  z_sw_plus_ = swing.y();
  touchdown_.begin_step();
  swing_z_target_ = z_sw_plus_;
  z_com_plus_ = model::com_relative_to_foot(data_, stance).position_m.y();
  plan_step_targets();
}

bool WalkingController::shift_done(double p_m) const {
  const double t_shift = t_ - t_state_start_ - params_.settle_s;
  if (t_shift < 0.0) return false;
  // The first step starts when the COM is within start_trigger_m of the shift's end, measured:
  // the legs' tracking lag then does not decide where the walk starts. A shift that never gets
  // there starts anyway one shift duration late.
  const double from = 0.5 * params_.hold_foot_spacing_m, to = params_.start_com_offset_m;
  const double remaining = (to - p_m) * (to >= from ? 1.0 : -1.0);
  return remaining <= params_.start_trigger_m || t_shift >= 2.0 * params_.weight_shift_s;
}

void WalkingController::plan_step_targets() {
  const double T = hlip_.step_period_s;
  const double v_goal = stop_requested_ ? 0.0 : params_.velocity_desired_mps;
  if (stop_requested_) v_correction_ = 0.0;  // stepping in place needs no speed correction
  // The first step of a walk is planned at rest; the speed ramps from the second on.
  const double dv = state_.steps > 0 ? params_.velocity_ramp_mps2 * T : 0.0;
  v_cmd_ += std::clamp(v_goal - v_cmd_, -dv, dv);
  const double v = v_cmd_ + v_correction_;
  state_.velocity_desired_mps = v_goal;
  state_.velocity_command_mps = v;
  if (params_.orbit == Orbit::kP2) {
    const double u_left = (1.0 + params_.p2_step_asymmetry) * p1_orbit(hlip_, v).u_star_m;
    const P2Orbit o = p2_orbit(hlip_, v, u_left);
    const int s = static_cast<int>(state_.stance);
    u_star_ = o.u_m[s];
    x_star_ = o.x_star[s];
    gain_ = gain_nominal_;
    return;
  }
  const P1Orbit o = p1_orbit(hlip_, v);
  u_star_ = o.u_star_m;
  if (params_.adaptive) {
    // Start from the nominal target; the estimate moves it to where stepping u* is periodic.
    const Eigen::Vector2d x_prev = adaptive_->accepted_updates() > 0 ? x_star_ : o.x_star;
    const Eigen::RowVector2d k_prev = adaptive_->accepted_updates() > 0 ? gain_ : gain_nominal_;
    const AdaptiveStepPlan plan = adaptive_step_plan(*adaptive_, u_star_, x_prev, k_prev);
    x_star_ = plan.x_star;
    gain_ = plan.K;
    if (params_.gain == GainType::kLqr) {
      // The LQR of the estimate, as the deadbeat gain is; an estimate whose Riccati iteration
      // does not converge keeps the previous gain.
      const LqrResult r = lqr_gain(adaptive_->A(), adaptive_->B(), params_.lqr_q, params_.lqr_r);
      gain_ = r.status == LqrStatus::kConverged ? r.K : k_prev;
    }
  } else {
    x_star_ = o.x_star;
    gain_ = gain_nominal_;
  }
}

double WalkingController::planned_step(const Eigen::Vector2d& x_now, double t_phase, double t_end,
                                       Eigen::Vector2d& x_pred) const {
  x_pred = ssp_transition(hlip_, std::max(0.0, t_end - t_phase)) * x_now;
  return step_length(gain_, x_pred, x_star_, u_star_);
}

void WalkingController::set_step_residual(const StepResidual& r) {
  residual_.step_length_m = std::isfinite(r.step_length_m) ? r.step_length_m : 0.0;
  residual_.step_time_s = std::isfinite(r.step_time_s) ? r.step_time_s : 0.0;
}

double WalkingController::nominal_step_duration() const {
  // A residual may lengthen the step to twice its period, or shorten it to the adaptation's floor.
  const double t_ssp = params_.hlip.t_ssp_s;
  return std::clamp(t_ssp + residual_.step_time_s, params_.step_time_min_s, 2.0 * t_ssp);
}

void WalkingController::integrate_speed_correction(double v_step, double gain, double limit_mps) {
  v_correction_ = std::clamp(v_correction_ + gain * (v_cmd_ - v_step), -limit_mps, limit_mps);
}

JointCommand WalkingController::fall(std::uint32_t fault) {
  state_.walk_state = WalkState::kFallen;
  state_.fault_flags |= fault;
  JointCommand cmd;
  cmd.mode = JointMode::kDamping;
  cmd.kd_Nms_per_rad.fill(params_.damping_kd_Nms_per_rad);
  return cmd;
}

JointCommand WalkingController::track(const Output5& y_des, const Output5& yd_des,
                                      bool right_contact, bool left_contact) {
  const IkResult ik = solve_ik(model_, robot_, state_.stance, y_des, yd_des,
                               have_ik_seed_ ? ik_seed_ : q_, params_.ik, ik_work_);
  telemetry_.set_ik(ik);
  model::Vector7 q_des = ik.q;
  // Out of reach by a little (a long step, a straight leg): the best iterate is the nearest pose;
  // it is commanded as any failed solve's is, but does not count towards the fault.
  const bool near_miss = !ik.ok && ik.q.allFinite() && ik.error <= params_.ik_fallback_error;
  if (ik.ok) {
    ik_failures_ = 0;
    ik_seed_ = ik.q;
    have_ik_seed_ = true;
  } else {
    if (!near_miss) ++ik_failures_;
    have_ik_seed_ = false;  // restart from the measurement next tick
    if (!q_des.allFinite()) q_des = q_;
  }
  Output5 y_act;
  Eigen::Matrix<double, kNumOutputs, model::kNq> J;
  walking_outputs(data_, state_.stance, y_act, J);
  telemetry_.set_outputs(y_des, y_act);
  JointCommand cmd;
  cmd.mode = JointMode::kActive;
  cmd.kp_Nm_per_rad = params_.kp;
  cmd.kd_Nms_per_rad = params_.kd;
  GravityCompensation gc;
  if (params_.gravity_compensation) {
    gc = gravity_compensation(model_, q_des, right_contact, left_contact, ik_work_);
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const auto range = robot_.joint_range(j);
    cmd.q_des_rad[j] = std::clamp(q_des[model::dof_of_joint(j)], range.min, range.max);
    cmd.qd_des_radps[j] = ik.qd[model::dof_of_joint(j)];
    cmd.tau_ff_Nm[j] = params_.gravity_compensation ? gc.tau_Nm[j] : 0.0;
  }
  armature_ff_.add_to(cmd, ik.ok);
  if (ik_failures_ > params_.ik_failures_max) return fall(kFaultIk);
  return cmd;
}

JointCommand WalkingController::update(const Observation& obs) {
  if (state_.walk_state == WalkState::kFallen) return fall(0);
  if (!finite(obs) || !obs.link_ok) return fall(kFaultObservation);
  t_ = obs.time_s;
  estimate(obs);
  const KinematicHlip kin = kinematic_hlip_state();
  const Eigen::Vector2d& x_kin = kin.x;
  telemetry_.values[kTelHlipCentroidal] = kin.centroidal_mps;
  // Walking: the filtered state; standing: the filter just follows the measurement.
  const bool walking = state_.walk_state == WalkState::kWalking;
  if (!walking || !params_.lip_estimator) estimator_.reset(x_kin);
  // The push observer learns only away from the impact (see adaptive.push_observer_phase).
  const double step_phase = (t_ - t_step_start_) / params_.hlip.t_ssp_s;
  const bool learn_push =
      step_phase >= params_.push_observer_phase[0] && step_phase <= params_.push_observer_phase[1];
  const Eigen::Vector2d x_filtered = walking && params_.lip_estimator
                                         ? estimator_.update(x_kin, kin.centroidal_mps, learn_push)
                                         : x_kin;
  // With the push observer, the state the step law and the adaptation see is the LIP's about
  // its shifted equilibrium: v' = lambda^2 p + d = lambda^2 (p + d / lambda^2), so a held push is
  // the nominal H-LIP with the COM d / lambda^2 further ahead (0 without the observer).
  const double p_shift = estimator_.disturbance() / (hlip_.lambda_per_s * hlip_.lambda_per_s);
  const Eigen::Vector2d x = x_filtered + Eigen::Vector2d(p_shift, 0.0);
  telemetry_.values[kTelHlipP] = x_filtered[0];
  telemetry_.values[kTelHlipV] = x_filtered[1];
  telemetry_.values[kTelHlipDisturbance] = estimator_.disturbance();

  const double z0 = params_.hlip.z0_m;
  const double pitch = params_.pitch_desired_rad;
  if (state_.walk_state != WalkState::kHold) {
    if (std::abs(obs.pelvis_pitch_rad - pitch) > params_.pitch_limit_rad) return fall(kFaultPitch);
    if (model::com_relative_to_foot(data_, state_.stance).position_m.y() <
        params_.com_height_min_m) {
      return fall(kFaultComLow);
    }
  }
  Output5 y_des, yd_des;
  switch (state_.walk_state) {
    case WalkState::kHold:
    case WalkState::kTouchdown:
    case WalkState::kStopped: {
      // Standing posture: COM over the stance foot at the walking height, other foot beside it;
      // after a stop, both feet stay where they are and the COM goes between them.
      if (state_.walk_state == WalkState::kStopped) {
        y_des << 0.5 * stopped_swing_x_, z0, stopped_swing_x_, 0.0, pitch;
      } else {
        y_des << 0.5 * params_.hold_foot_spacing_m, z0, params_.hold_foot_spacing_m, 0.0, pitch;
      }
      yd_des.setZero();
      if (state_.walk_state == WalkState::kTouchdown) {
        // Weight shift after settling, on both feet: a smoothstep of the COM from between the
        // feet to start_com_offset_m from the first stance foot, ending at rest.
        const double t_shift = t_ - t_state_start_ - params_.settle_s;
        if (t_shift > 0.0) {
          const double d = params_.weight_shift_s;
          const double s = d > 0.0 ? std::min(1.0, t_shift / d) : 1.0;
          const double from = 0.5 * params_.hold_foot_spacing_m, to = params_.start_com_offset_m;
          y_des[0] = from + s * s * (3.0 - 2.0 * s) * (to - from);
          yd_des[0] = d > 0.0 ? 6.0 * s * (1.0 - s) / d * (to - from) : 0.0;
        }
      }
      state_.phase_time_s = t_ - t_state_start_;
      const bool down = obs.contact_right || obs.contact_left;
      const bool hold = state_.walk_state == WalkState::kHold;
      if (hold && down) {
        state_.walk_state = WalkState::kTouchdown;
        t_state_start_ = t_;
      } else if (state_.walk_state == WalkState::kTouchdown && !stop_requested_ &&
                 shift_done(x_kin[0])) {
        state_.walk_state = WalkState::kWalking;
        t_state_start_ = t_;
        begin_step(t_, params_.first_stance);
        break;
      }
      // In the air the base is carried; standing, both feet bear the weight.
      const bool carried = state_.walk_state == WalkState::kHold;
      return track(y_des, yd_des, !carried, !carried);
    }
    case WalkState::kWalking:
    case WalkState::kFallen:
      break;
  }

  // --- walking ---
  const double t_ssp = params_.hlip.t_ssp_s;
  double t_phase = t_ - t_step_start_;
  const Side swing = other(state_.stance);
  // The switch's min phase stays the nominal step's (a shortened step lands no sooner than that).
  const Eigen::Vector2d swing_foot = model::foot_relative_to_foot(data_, swing, state_.stance);
  if (touchdown_.update(params_.touchdown, t_phase, t_ssp, t_step_end_, contact_of(obs, swing),
                        swing_foot.y(), swing_z_target_) != TouchdownCause::kNone) {
    // Touchdown of the swing foot: x is the pre-impact state in the old stance frame.
    const double u_real = swing_foot.x();
    // A step the step-time adaptation shortened is no sample of the S2S map of period t_ssp.
    // Fed to the update (as landed, or carried on to t_ssp by the LIP), such samples restored the
    // speed under held pushes but made the walk against an aft push chaotic: 5 N held aft walked
    // 1-4 of 8 seeds instead of 7-8 (docs/disturbances.md).
    const bool nominal_step = std::abs(t_step_end_ - t_ssp) <= 1e-9;
    if (params_.adaptive && have_prev_impact_ && nominal_step) {
      adaptive_->update(x_prev_impact_, u_prev_impact_, x);
    }
    x_prev_impact_ = x;
    // The S2S model maps the step the controller commands, not the one the contact points show:
    // the controller can only choose the former, and the rolling feet and the swing leg's
    // tracking put the realised step ~5 % off it. Adapted on realised steps, the estimated map
    // placed its target x* for u* off the orbit the commands produce: 0.28 m/s at 0.2 before the
    // push (docs/disturbances.md).
    u_prev_impact_ = u_commanded_;
    have_prev_impact_ = true;
    if (params_.velocity_integrator && boom_speed_count_ > 0) {
      const double v_step = boom_speed_sum_ / static_cast<double>(boom_speed_count_);
      integrate_speed_correction(v_step, params_.velocity_integrator_gain,
                                 params_.velocity_integrator_limit_mps);
    }
    if (params_.step_integrator && nominal_step) {
      // The step's commanded speed: its last planned length over its period. A shortened step is
      // a recovery, not the gait the speed is set by.
      integrate_speed_correction(u_commanded_ / hlip_.step_period_s, params_.step_integrator_gain,
                                 params_.step_integrator_limit_mps);
    }
    state_.last_step_length_m = u_real;
    ++state_.steps;
    estimator_.change_stance(u_real);
    begin_step(t_, swing);
    t_phase = 0.0;
    if (stop_step_) {
      // The last step has landed: stand with the feet where they are, the COM between them.
      state_.walk_state = WalkState::kStopped;
      t_state_start_ = t_;
      stopped_swing_x_ = x_sw_plus_;
      return track((Output5() << 0.5 * x_sw_plus_, z0, x_sw_plus_, 0.0, pitch).finished(),
                   Output5::Zero(), true, true);
    }
    // Stepping in place slowly enough: the next step goes to the standing spacing. A point-foot
    // biped cannot stand on one spot; with the feet apart it stands statically.
    stop_step_ =
        stop_requested_ && std::abs(v_cmd_) < 1e-9 && std::abs(x[1]) < params_.stop_speed_mps;
  }
  state_.phase_time_s = t_phase;
  boom_speed_sum_ += obs.boom_forward_speed_mps;
  ++boom_speed_count_;

  const Eigen::Vector2d xs =
      (params_.lip_estimator ? estimator_.state() : x_kin) + Eigen::Vector2d(p_shift, 0.0);
  Eigen::Vector2d x_pred;
  double u_plan = planned_step(xs, t_phase, t_step_end_, x_pred);
  const double u_adapt = params_.step_time_adapt_above_m;
  const double t_min = std::max(params_.step_time_min_s, t_phase);
  if (params_.step_time_adaptation && !stop_step_ && std::abs(u_plan) > u_adapt &&
      t_step_end_ > t_min) {
    // The latest end in [t_min, t_step_end_] whose step is within u_adapt, by bisection: |u|
    // grows with the remaining time while the state runs away. The end only moves earlier.
    Eigen::Vector2d x_try;
    double lo = t_min, hi = t_step_end_;
    if (std::abs(planned_step(xs, t_phase, lo, x_try)) <= u_adapt) {
      for (int i = 0; i < 12; ++i) {
        const double mid = 0.5 * (lo + hi);
        (std::abs(planned_step(xs, t_phase, mid, x_try)) <= u_adapt ? lo : hi) = mid;
      }
    }
    if (t_step_end_ >= nominal_step_duration() - 1e-9) ++shortened_steps_;
    t_step_end_ = lo;
    u_plan = planned_step(xs, t_phase, t_step_end_, x_pred);
  }
  const double u_max = params_.step_length_max_m;
  const double u = stop_step_ ? params_.hold_foot_spacing_m
                              : std::clamp(u_plan + residual_.step_length_m, -u_max, u_max);
  telemetry_.values[kTelHlipPPred] = x_pred[0];
  telemetry_.values[kTelHlipVPred] = x_pred[1];
  telemetry_.values[kTelStepLength] = u;
  u_commanded_ = u;

  GaitParams gait = params_.gait;
  gait.t_ssp_s = t_step_end_;  // the Bezier curves over the (possibly shortened) step
  const OutputTargets g =
      gait_outputs(gait, t_phase, x_sw_plus_, z_sw_plus_, z_com_plus_, u, pitch);
  double swing_z_des = g.swing_z_m, swing_zd = g.swing_z_dot_mps;
  if (t_phase > t_step_end_) {
    // Late touchdown: keep reaching for the ground instead of hovering at the end point.
    swing_z_des = params_.gait.swing_z_end_m - params_.late_descent_mps * (t_phase - t_step_end_);
    swing_zd = -params_.late_descent_mps;
  }
  // COM x follows the measurement: the pendulum moves it; the stance leg holds height and pitch.
  const double p_kin = x_kin[0];
  swing_z_target_ = swing_z_des;
  y_des << p_kin, g.com_z_m, g.swing_x_m, swing_z_des, g.pitch_rad;
  // The IK's feed-forward is p' itself: the state's v less the swing leg's share, less the roll.
  const double p_rate = (xs[1] - kin.centroidal_mps) / (1.0 + params_.hlip.foot_roll_ratio);
  yd_des << p_rate, g.com_z_dot_mps, g.swing_x_dot_mps, swing_zd, g.pitch_dot_radps;

  return track(y_des, yd_des, state_.stance == Side::kRight, state_.stance == Side::kLeft);
}

}  // namespace stride::control
