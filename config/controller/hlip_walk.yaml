# H-LIP walking controller (paper §IV). Every tunable number of the controller lives here;
# scenarios include this file and override what they change.
rate_hz: 1000                  # control rate (the servo below runs at the physics rate)

hlip:
  z0_m: 0.34                   # H-LIP COM height above the stance foot
  t_ssp_s: 0.3                 # single-support duration (= step period, no DSP on rigid feet)
  t_dsp_s: 0.0
  gravity_mps2: 9.81
  orbit: p1                    # p1 | p2
  p2_left_stance_step_m: 0.06  # P2 only: step taken at the end of a left-stance step
  gain: deadbeat               # deadbeat | lqr (u = u* + K (x_pre - x*))
  lqr_q_diag: [1.0, 1.0]
  lqr_r: 1.0
  velocity_desired_mps: 0.2
  velocity_ramp_mps2: 0.5      # the desired speed ramps up from 0 at the first step
  step_length_max_m: 0.25      # |step length| clamp

# Once-per-step integral of the speed error. The robot is not a LIP (legs are half its mass,
# rolling feet), so the nominal H-LIP walks at an offset speed (docs/controller.md); this removes it without touching the S2S gains. Off = the paper's plain controller.
velocity_integrator:
  enabled: false
  gain: 0.3
  limit_mps: 0.15

adaptive:                      # adaptive S2S, paper eq. (2)-(3)
  enabled: false
  gamma: 0.4                   # Gamma = gamma I (paper: 0.4 I)
  max_abs_param: 100.0         # box bound on the entries of Theta

gait:
  swing_height_m: 0.04         # swing-foot apex at mid-step
  swing_z_end_m: -0.01         # swing target at the end of SSP: below ground so the foot strikes
  pitch_desired_rad: 0.0
  touchdown_min_phase: 0.5     # swing contact accepted from this fraction of t_ssp
  step_timeout_phase: 1.5      # stance switches anyway at this fraction (late touchdown)
  late_descent_mps: 0.2        # after t_ssp the swing target keeps descending at this speed

ik:
  max_iterations: 10
  tolerance: 1.0e-7            # max |y - y_des| (m, rad)
  max_step_rad: 0.5
  damping: 1.0e-4               # Levenberg-Marquardt damping, matters only near straight legs

# H-LIP state [p, v] from encoders + IMU: a steady-state Kalman filter with the LIP as the
# process model and the kinematic COM position as measurement. The kinematic velocity (from the
# encoder velocity estimate) lags during steps; fusing it walked the simulated robot backwards.
estimator:
  lip_filter: true
  # The ratio of these two sets the filter's bandwidth, (q/(r dt))^(1/4): 20 Hz here. At 45 Hz
  # (accel 5.0) the filter passed the mm jumps of the kinematic p on grains (the contact point
  # hops between grains, the stance foot micro-slips) through as +-0.3 m/s velocity spikes that
  # the per-tick step planner turned into +-0.1 m swing-target jumps: the falls of docs/terrain.md.
  # (The real kinematic p noise from encoder counts and IMU pitch is nearer 0.5-1 mm.)
  accel_noise_mps2: 1.0          # process noise density: how far the robot is from a LIP
  position_noise_m: 0.002        # kinematic p noise (1 sigma)
  fuse_kinematic_velocity: false
  velocity_noise_mps: 0.15       # kinematic v noise (1 sigma), used only when fused

joint_pd:
  kp_hip_Nm_per_rad: 40.0
  kp_knee_Nm_per_rad: 40.0
  kd_hip_Nms_per_rad: 1.0
  kd_knee_Nms_per_rad: 1.0
  safe_damping_kd_Nms_per_rad: 1.0   # damping gain of the safe state
  gravity_compensation: true

startup:
  settle_s: 0.3                # standing after touchdown before the first step
  stop_speed_mps: 0.1          # after a stop request, stand still at a touchdown slower than this
  first_stance: right
  foot_spacing_m: -0.1         # standing (and the last step of a stop): the other foot's x
                               # relative to the stance foot; a point-foot biped stands only
                               # with its feet apart

safety:
  pitch_limit_rad: 0.7
  com_height_min_m: 0.2
  ik_failures_max: 50
