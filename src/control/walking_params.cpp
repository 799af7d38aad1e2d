#include <cmath>
#include <limits>

#include "control/walking_controller.hpp"

namespace stride::control {

TouchdownParams parse_touchdown_params(const config::Section& s) {
  TouchdownParams p;
  p.min_phase = s.number("touchdown_min_phase", 0.0, 1.0);
  p.timeout_phase = s.number("step_timeout_phase", 1.0, 3.0);
  p.switch_height_max_m = s.number("touchdown_switch_height_max_m", 0.0, 0.2);
  p.blocked_margin_m = s.number("touchdown_blocked_margin_m", 0.0, 0.1);
  return p;
}

WalkingParams parse_walking_params(const config::Section& c) {
  WalkingParams p;
  p.rate_hz = c.number("rate_hz", 50.0, 10000.0);

  const auto h = c.child("hlip");
  p.hlip.z0_m = h.number("z0_m", 0.15, 0.6);
  p.hlip.t_ssp_s = h.number("t_ssp_s", 0.1, 2.0);
  p.hlip.t_dsp_s = h.number("t_dsp_s", 0.0, 1.0);
  p.hlip.gravity_mps2 = h.number("gravity_mps2", 0.1, 100.0);
  // auto: derived from the robot's kinematics by the controller (NaN until then).
  p.hlip.foot_roll_ratio = h.number_or_auto("foot_roll_ratio", 0.0, 1.0)
                               .value_or(std::numeric_limits<double>::quiet_NaN());
  p.orbit = h.choice("orbit", {"p1", "p2"}) == "p1" ? Orbit::kP1 : Orbit::kP2;
  p.p2_step_asymmetry = h.number("p2_step_asymmetry", -0.9, 0.9);
  p.gain =
      h.choice("gain", {"deadbeat", "lqr"}) == "deadbeat" ? GainType::kDeadbeat : GainType::kLqr;
  const auto q = h.numbers("lqr_q_diag", 2, 0.0, 1e6);
  p.lqr_q = Eigen::Vector2d(q[0], q[1]).asDiagonal();
  p.lqr_r = h.number("lqr_r", 1e-9, 1e6);
  p.velocity_desired_mps = h.number("velocity_desired_mps", -0.6, 0.6);
  p.velocity_ramp_mps2 = h.number("velocity_ramp_mps2", 0.01, 10.0);
  p.step_length_max_m = h.number("step_length_max_m", 0.01, 0.4);

  const auto vi = c.child("velocity_integrator");
  p.velocity_integrator = vi.boolean("enabled");
  p.velocity_integrator_gain = vi.number("gain", 0.0, 1.0);
  p.velocity_integrator_limit_mps = vi.number("limit_mps", 0.0, 0.5);

  const auto si = c.child("step_integrator");
  p.step_integrator = si.boolean("enabled");
  p.step_integrator_gain = si.number("gain", 0.0, 1.0);
  p.step_integrator_limit_mps = si.number("limit_mps", 0.0, 0.5);
  if (p.step_integrator && p.velocity_integrator) {
    si.fail("enabled",
            "the step and the velocity integrator share the speed correction: "
            "enable one (controller.velocity_integrator.enabled is true)");
  }

  const auto ad = c.child("adaptive");
  p.adaptive = ad.boolean("enabled");
  p.adaptive_gamma = ad.number("gamma", 0.0, 1.99);
  p.adaptive_max_abs_param = ad.number("max_abs_param", 1e-3, 1e6);
  // The push observer is part of the adaptive variant: the fixed H-LIP stays the paper's.
  const bool push_observer = ad.boolean("push_observer");
  p.estimator.estimate_disturbance = p.adaptive && push_observer;
  p.estimator.disturbance_noise_mps3 = ad.number("push_observer_noise_mps3", 0.01, 1000.0);
  const auto window = ad.numbers("push_observer_phase", 2, 0.0, 3.0);
  if (!(window[0] < window[1])) ad.fail("push_observer_phase", "must be [from, to] with from < to");
  p.push_observer_phase = {window[0], window[1]};
  if (p.adaptive && p.orbit != Orbit::kP1) {
    ad.fail("enabled", "adaptive S2S is implemented for the P1 orbit only (hlip.orbit: p1)");
  }

  const auto g = c.child("gait");
  p.gait.t_ssp_s = p.hlip.t_ssp_s;
  p.gait.z0_m = p.hlip.z0_m;
  p.gait.swing_height_m = g.number("swing_height_m", 0.005, 0.2);
  p.gait.swing_z_end_m = g.number("swing_z_end_m", -0.05, 0.0);
  p.pitch_desired_rad = g.number("pitch_desired_rad", -0.5, 0.5);
  p.touchdown = parse_touchdown_params(g);
  p.late_descent_mps = g.number("late_descent_mps", 0.0, 2.0);
  p.step_time_adaptation = g.boolean("step_time_adaptation");
  p.step_time_min_s = g.number("step_time_min_s", 0.05, 2.0);
  p.step_time_adapt_above_m = g.number("step_time_adapt_above_m", 0.01, 0.4);
  if (p.step_time_min_s > p.hlip.t_ssp_s) {
    g.fail("step_time_min_s", "must not exceed controller.hlip.t_ssp_s");
  }

  const auto ik = c.child("ik");
  p.ik.max_iterations = ik.integer("max_iterations", 1, 100);
  p.ik.tolerance = ik.number("tolerance", 1e-12, 1e-2);
  p.ik.max_step_rad = ik.number("max_step_rad", 0.01, 3.0);
  p.ik.damping = ik.number("damping", 0.0, 1.0);

  const auto es = c.child("estimator");
  p.lip_estimator = es.boolean("lip_filter");
  p.estimator.accel_noise_mps2 = es.number("accel_noise_mps2", 1e-3, 1e3);
  p.estimator.position_noise_m = es.number("position_noise_m", 1e-6, 1.0);
  p.estimator.velocity_noise_mps = es.number("velocity_noise_mps", 1e-6, 10.0);
  p.estimator.fuse_kinematic_velocity = es.boolean("fuse_kinematic_velocity");
  p.estimator.position_rate_noise_mps = es.number("position_rate_noise_mps", 0.0, 10.0);
  p.velocity_from_angular_momentum =
      es.choice("velocity", {"com", "angular_momentum"}) == "angular_momentum";

  const auto pd = c.child("joint_pd");
  const double kp_hip = pd.number("kp_hip_Nm_per_rad", 0.0, 1000.0);
  const double kp_knee = pd.number("kp_knee_Nm_per_rad", 0.0, 1000.0);
  const double kd_hip = pd.number("kd_hip_Nms_per_rad", 0.0, 50.0);
  const double kd_knee = pd.number("kd_knee_Nms_per_rad", 0.0, 50.0);
  p.kp = {kp_hip, kp_knee, kp_hip, kp_knee};
  p.kd = {kd_hip, kd_knee, kd_hip, kd_knee};
  p.damping_kd_Nms_per_rad = pd.number("safe_damping_kd_Nms_per_rad", 0.0, 50.0);
  p.gravity_compensation = pd.boolean("gravity_compensation");
  p.armature_feedforward = pd.boolean("armature_feedforward");

  const auto st = c.child("startup");
  p.settle_s = st.number("settle_s", 0.0, 10.0);
  p.weight_shift_s = st.number("weight_shift_s", 0.0, 10.0);
  p.start_com_offset_m = st.number("start_com_offset_m", -0.05, 0.05);
  p.start_trigger_m = st.number("start_trigger_m", 0.0, 0.05);
  p.stop_speed_mps = st.number("stop_speed_mps", 0.0, 1.0);
  p.first_stance =
      st.choice("first_stance", {"right", "left"}) == "right" ? Side::kRight : Side::kLeft;
  p.hold_foot_spacing_m = st.number("foot_spacing_m", -0.2, 0.2);

  const auto sf = c.child("safety");
  p.pitch_limit_rad = sf.number("pitch_limit_rad", 0.05, 1.5);
  p.com_height_min_m = sf.number("com_height_min_m", 0.0, 0.5);
  p.ik_failures_max = sf.integer("ik_failures_max", 0, 100000);
  p.ik_fallback_error = sf.number("ik_fallback_error", 0.0, 0.2);
  if (p.com_height_min_m >= p.hlip.z0_m) {
    sf.fail("com_height_min_m", "must be below controller.hlip.z0_m");
  }
  return p;
}

}  // namespace stride::control
