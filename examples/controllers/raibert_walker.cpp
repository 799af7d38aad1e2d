#include "controllers/raibert_walker.hpp"

#include <algorithm>
#include <cmath>

#include "control/gravity_compensation.hpp"
#include "control/walking_controller.hpp"

namespace stride::examples {

RaibertParams parse_raibert_params(const config::Section& c) {
  RaibertParams p;
  p.rate_hz = c.number("rate_hz", 50.0, 10000.0);
  const auto r = c.child("raibert");
  p.step_period_s = r.number("step_period_s", 0.1, 1.0);
  p.com_height_m = r.number("com_height_m", 0.2, 0.45);
  p.velocity_desired_mps = r.number("velocity_desired_mps", -0.5, 0.5);
  p.velocity_ramp_mps2 = r.number("velocity_ramp_mps2", 0.01, 10.0);
  p.speed_gain_s = r.number("speed_gain_s", 0.0, 1.0);
  p.estimator_accel_noise_mps2 = r.number("estimator_accel_noise_mps2", 1e-3, 1e3);
  p.estimator_position_noise_m = r.number("estimator_position_noise_m", 1e-6, 1.0);
  p.speed_integral_gain = r.number("speed_integral_gain", 0.0, 1.0);
  p.speed_integral_limit_mps = r.number("speed_integral_limit_mps", 0.0, 0.5);
  p.step_length_max_m = r.number("step_length_max_m", 0.01, 0.4);
  p.touchdown = control::parse_touchdown_params(r);
  p.gait.t_ssp_s = p.step_period_s;
  p.gait.z0_m = p.com_height_m;
  p.gait.swing_height_m = r.number("swing_height_m", 0.005, 0.2);
  p.gait.swing_z_end_m = r.number("swing_z_end_m", -0.05, 0.0);
  p.settle_s = r.number("settle_s", 0.0, 10.0);
  p.foot_spacing_m = r.number("foot_spacing_m", -0.2, 0.2);
  p.pitch_limit_rad = r.number("pitch_limit_rad", 0.05, 1.5);

  const auto ik = c.child("ik");
  p.ik.max_iterations = ik.integer("max_iterations", 1, 100);
  p.ik.tolerance = ik.number("tolerance", 1e-12, 1e-2);
  p.ik.max_step_rad = ik.number("max_step_rad", 0.01, 3.0);
  p.ik.damping = ik.number("damping", 0.0, 1.0);

  const auto pd = c.child("joint_pd");
  const double kp_hip = pd.number("kp_hip_Nm_per_rad", 0.0, 1000.0);
  const double kp_knee = pd.number("kp_knee_Nm_per_rad", 0.0, 1000.0);
  const double kd_hip = pd.number("kd_hip_Nms_per_rad", 0.0, 50.0);
  const double kd_knee = pd.number("kd_knee_Nms_per_rad", 0.0, 50.0);
  p.kp = {kp_hip, kp_knee, kp_hip, kp_knee};
  p.kd = {kd_hip, kd_knee, kd_hip, kd_knee};
  p.damping_kd_Nms_per_rad = pd.number("safe_damping_kd_Nms_per_rad", 0.0, 50.0);
  control::validate_gait_params(p.gait);
  return p;
}

RaibertWalker::RaibertWalker(const model::RobotDescription& robot, const RaibertParams& params)
    : robot_(robot),
      model_(model::make_planar_model(robot)),
      params_(params),
      estimator_([&] {
        control::LipEstimatorParams e;
        e.lambda_per_s = std::sqrt(model_.gravity_mps2 / params.com_height_m);
        e.dt_s = 1.0 / params.rate_hz;
        e.accel_noise_mps2 = params.estimator_accel_noise_mps2;
        e.position_noise_m = params.estimator_position_noise_m;
        return e;
      }()),
      lambda_per_s_(std::sqrt(model_.gravity_mps2 / params.com_height_m)),
      armature_ff_(robot.joint_armature_kgm2(), params.rate_hz) {}

void RaibertWalker::reset(const Observation& first) {
  state_ = ControllerState{};
  stop_requested_ = false;
  have_seed_ = false;
  v_goal_ = 0.0;
  v_correction_ = 0.0;
  t_ = t_state_start_ = t_step_start_ = first.time_s;
}

JointCommand RaibertWalker::fall() {
  state_.walk_state = WalkState::kFallen;
  JointCommand cmd;
  cmd.mode = JointMode::kDamping;
  cmd.kd_Nms_per_rad.fill(params_.damping_kd_Nms_per_rad);
  return cmd;
}

void RaibertWalker::begin_step(Side stance) {
  state_.stance = stance;
  armature_ff_.restart();  // the legs swap roles: the joint targets jump
  t_step_start_ = t_;
  const Eigen::Vector2d swing = model::foot_relative_to_foot(data_, other(stance), stance);
  x_sw_plus_ = swing.x();
  z_sw_plus_ = swing.y();
  z_com_plus_ = model::com_relative_to_foot(data_, stance).position_m.y();
  touchdown_.begin_step();
  swing_z_target_ = z_sw_plus_;
  const double goal = stop_requested_ ? 0.0 : params_.velocity_desired_mps;
  const double dv = params_.velocity_ramp_mps2 * params_.step_period_s;
  v_goal_ += std::clamp(goal - v_goal_, -dv, dv);
  state_.velocity_desired_mps = goal;
}

JointCommand RaibertWalker::track(const control::Output5& y_des, const control::Output5& yd_des,
                                  bool right_contact, bool left_contact) {
  const control::IkResult ik = control::solve_ik(model_, robot_, state_.stance, y_des, yd_des,
                                                 have_seed_ ? ik_seed_ : q_, params_.ik, work_);
  have_seed_ = ik.ok;
  if (ik.ok) ik_seed_ = ik.q;
  telemetry_.set_ik(ik);
  const model::Vector7 q_des = ik.q.allFinite() ? ik.q : q_;
  control::Output5 y;
  Eigen::Matrix<double, control::kNumOutputs, model::kNq> J;
  control::walking_outputs(data_, state_.stance, y, J);
  const control::GravityCompensation gc =
      control::gravity_compensation(model_, q_des, right_contact, left_contact, work_);
  JointCommand cmd;
  cmd.mode = JointMode::kActive;
  cmd.kp_Nm_per_rad = params_.kp;
  cmd.kd_Nms_per_rad = params_.kd;
  for (int j = 0; j < kNumJoints; ++j) {
    const auto range = robot_.joint_range(j);
    cmd.q_des_rad[j] = std::clamp(q_des[model::dof_of_joint(j)], range.min, range.max);
    cmd.qd_des_radps[j] = ik.qd[model::dof_of_joint(j)];
    cmd.tau_ff_Nm[j] = gc.tau_Nm[j];
  }
  armature_ff_.add_to(cmd, ik.ok);
  telemetry_.set_outputs(y_des, y);
  return cmd;
}

JointCommand RaibertWalker::update(const Observation& obs) {
  if (state_.walk_state == WalkState::kFallen) return fall();
  if (!obs.link_ok || !std::isfinite(obs.pelvis_pitch_rad)) return fall();
  t_ = obs.time_s;
  // What the hardware measures -> the planar model (base x, z drop out of everything relative).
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
  const auto rel = model::com_relative_to_foot(data_, state_.stance);
  const Eigen::Vector2d x_kin(rel.position_m.x(), rel.velocity_mps.x());
  const bool walking = state_.walk_state == WalkState::kWalking;
  if (!walking) estimator_.reset(x_kin);
  const Eigen::Vector2d x = walking ? estimator_.update(x_kin) : x_kin;
  telemetry_.values[control::kTelHlipP] = x[0];
  telemetry_.values[control::kTelHlipV] = x[1];
  const double z0 = params_.com_height_m;
  const double p = x_kin[0];
  control::Output5 y_des, yd_des;
  if (state_.walk_state != WalkState::kHold &&
      std::abs(obs.pelvis_pitch_rad) > params_.pitch_limit_rad) {
    return fall();
  }
  if (state_.walk_state != WalkState::kWalking) {
    // Hold (in the air) and touchdown (standing): COM between the feet at walking height.
    if (state_.walk_state == WalkState::kHold && (obs.contact_right || obs.contact_left)) {
      state_.walk_state = WalkState::kTouchdown;
      t_state_start_ = t_;
    }
    const bool standing = state_.walk_state == WalkState::kTouchdown;
    if (standing && t_ - t_state_start_ >= params_.settle_s && !stop_requested_) {
      state_.walk_state = WalkState::kWalking;
      begin_step(Side::kRight);
    } else {
      y_des << 0.5 * params_.foot_spacing_m, z0, params_.foot_spacing_m, 0.0, 0.0;
      yd_des.setZero();
      state_.phase_time_s = t_ - t_state_start_;
      return track(y_des, yd_des, standing, standing);
    }
  }

  const double T = params_.step_period_s;
  double t_phase = t_ - t_step_start_;
  const Side swing = other(state_.stance);
  const bool swing_down = swing == Side::kRight ? obs.contact_right : obs.contact_left;
  const Eigen::Vector2d swing_foot = model::foot_relative_to_foot(data_, swing, state_.stance);
  if (touchdown_.update(params_.touchdown, t_phase, T, T, swing_down, swing_foot.y(),
                        swing_z_target_) != control::TouchdownCause::kNone) {
    const double u_real = swing_foot.x();
    state_.last_step_length_m = u_real;
    estimator_.change_stance(u_real);
    ++state_.steps;
    if (step_speed_count_ > 0) {
      const double v_step = step_speed_sum_ / static_cast<double>(step_speed_count_);
      const double lim = params_.speed_integral_limit_mps;
      v_correction_ =
          std::clamp(v_correction_ + params_.speed_integral_gain * (v_goal_ - v_step), -lim, lim);
    }
    step_speed_sum_ = 0.0;
    step_speed_count_ = 0;
    begin_step(swing);
    t_phase = 0.0;
  }
  step_speed_sum_ += obs.boom_forward_speed_mps;
  ++step_speed_count_;
  state_.phase_time_s = t_phase;

  // The COM at touchdown, from the pendulum p'' = lambda^2 p over the rest of the step.
  const Eigen::Vector2d xs = estimator_.state();
  const double tau = std::max(0.0, T - t_phase);
  const double c = std::cosh(lambda_per_s_ * tau), sh = std::sinh(lambda_per_s_ * tau);
  const double p_td = c * xs[0] + sh / lambda_per_s_ * xs[1];
  const double v_td = lambda_per_s_ * sh * xs[0] + c * xs[1];
  // Raibert's law, relative to the stance foot: COM at touchdown + neutral point + correction.
  const double v_target = v_goal_ + v_correction_;
  state_.velocity_command_mps = v_target;
  const double u = std::clamp(p_td + 0.5 * v_td * T + params_.speed_gain_s * (v_td - v_target),
                              -params_.step_length_max_m, params_.step_length_max_m);
  telemetry_.values[control::kTelHlipPPred] = p_td;
  telemetry_.values[control::kTelHlipVPred] = v_td;
  telemetry_.values[control::kTelStepLength] = u;

  const control::OutputTargets g =
      control::gait_outputs(params_.gait, t_phase, x_sw_plus_, z_sw_plus_, z_com_plus_, u, 0.0);
  swing_z_target_ = g.swing_z_m;
  y_des << p, g.com_z_m, g.swing_x_m, g.swing_z_m, g.pitch_rad;
  yd_des << xs[1], g.com_z_dot_mps, g.swing_x_dot_mps, g.swing_z_dot_mps, 0.0;
  return track(y_des, yd_des, state_.stance == Side::kRight, state_.stance == Side::kLeft);
}

}  // namespace stride::examples
