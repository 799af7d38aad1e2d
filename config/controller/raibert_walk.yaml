# The example controller of docs/tutorials/write-a-controller.md (examples/controllers/):
# Raibert-style foot placement instead of the H-LIP step planner, the library's Bezier swing, IK
# and gravity compensation. Selected by `type: raibert`; every key below is read by
# examples::parse_raibert_params.
type: raibert
rate_hz: 1000

raibert:
  step_period_s: 0.3           # swing duration T
  com_height_m: 0.34           # COM height above the stance foot
  velocity_desired_mps: 0.2
  velocity_ramp_mps2: 0.5      # the desired speed ramps up from 0 at the first step
  speed_gain_s: 0.1            # k_v in u = p_td + v T / 2 + k_v (v - v_des)
  estimator_accel_noise_mps2: 1.0   # LIP Kalman filter of the COM state (control/lip_estimator):
                                    # ~20 Hz, as the H-LIP walker; at 5.0 (45 Hz) the 500 Hz joint
                                    # reports of the link make the walk jitter (COM-speed std 0.19)
  estimator_position_noise_m: 0.002
  speed_integral_gain: 0.3     # per step: this fraction of the step's speed error is added
  speed_integral_limit_mps: 0.15
  step_length_max_m: 0.25
  touchdown_min_phase: 0.5     # swing contact accepted from this fraction of T
  step_timeout_phase: 1.5      # stance switches anyway at this fraction
  # A closed swing switch counts only with the foot at most this high above the stance foot (by
  # the encoders and the pitch) and after it was seen open in the step: a switch stuck closed or
  # chattering in the air ends no step. Touchdowns measured on rigid ground and pebbles: -0.006
  # to +0.008 m (docs/controller.md).
  touchdown_switch_height_max_m: 0.015
  # After T, a foot this far above its target (swing_z_end_m, below the ground) is held by the
  # ground: a touchdown without the switch (a switch stuck open), before the timeout.
  touchdown_blocked_margin_m: 0.01
  swing_height_m: 0.04
  swing_z_end_m: -0.01
  settle_s: 0.3
  foot_spacing_m: -0.1         # standing: the other foot's x relative to the stance foot
  pitch_limit_rad: 0.7

ik:
  max_iterations: 10
  tolerance: 1.0e-7
  max_step_rad: 0.5
  damping: 1.0e-4

joint_pd:
  kp_hip_Nm_per_rad: 40.0
  kp_knee_Nm_per_rad: 40.0
  kd_hip_Nms_per_rad: 1.0
  kd_knee_Nms_per_rad: 1.0
  safe_damping_kd_Nms_per_rad: 1.0
