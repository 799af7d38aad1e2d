# H-LIP walking controller (paper §IV). Every tunable number of the controller lives here;
# scenarios include this file and override what they change.
rate_hz: 1000                  # control rate (the servo below runs at the physics rate)

hlip:
  z0_m: 0.34                   # H-LIP COM height above the stance foot
  t_ssp_s: 0.3                 # single-support duration (= step period, no DSP on rigid feet)
  t_dsp_s: 0.0
  gravity_mps2: 9.81
  # Round feet: the contact point advances by this fraction of the COM's advance relative to it
  # (p' = v / (1 + rho), steps u* = v T / (1 + rho); docs/controller.md). auto = foot radius x
  # d(stance shin angle)/dp at the standing pose, from the robot description (0.10 for STRIDE).
  foot_roll_ratio: auto
  orbit: p1                    # p1 | p2
  p2_step_asymmetry: 0.3       # P2 only: left-stance step (1 + a) v T, right-stance (1 - a) v T
  gain: deadbeat               # deadbeat | lqr (u = u* + K (x_pre - x*))
  lqr_q_diag: [1.0, 1.0]
  lqr_r: 1.0
  velocity_desired_mps: 0.2
  velocity_ramp_mps2: 0.3      # the desired speed ramps up from 0 after the first step
  step_length_max_m: 0.25      # |step length| clamp

# Once-per-step integral of the boom speed's error: an extension, not the paper's controller, and
# it feeds back the signal that velocity_error_mps grades (scenario rigid_walk_integrator).
velocity_integrator:
  enabled: false
  gain: 0.3
  limit_mps: 0.15

# Once-per-step integral of the step's own command (its length over its period) against the
# desired speed: no measurement enters it. It holds the mean commanded step at v T where the S2S
# feedback settles off it (docs/controller.md). Off: not the paper's controller.
step_integrator:
  enabled: false
  gain: 0.3
  limit_mps: 0.15

adaptive:                      # adaptive S2S, paper eq. (2)-(3)
  enabled: false
  gamma: 0.4                   # Gamma = gamma I (paper: 0.4 I)
  max_abs_param: 100.0         # box bound on the entries of Theta
  # Push observer (adaptive only): the LIP filter also estimates an external acceleration d of v
  # (v' = lambda^2 p + d, a push seen as the COM drifting from the LIP), and the step law and the
  # adaptation plan about the shifted equilibrium p + d / lambda^2. Off: at 5 N it kept the speed
  # under held pushes (0.04 m/s error after instead of 0.31) but walked 4-6 of 8 aft-push runs
  # instead of 8 (docs/disturbances.md).
  push_observer: false
  push_observer_noise_mps3: 3.0   # random-walk density of d: how fast it follows a push
  push_observer_phase: [0.2, 3.0] # step phases (t / t_ssp) in which d is corrected (not at impact)

gait:
  swing_height_m: 0.04         # swing-foot apex at mid-step
  # Swing target height at the end of the SSP. 0: the foot meets the ground at t_ssp, still moving
  # down (the Bezier's end slope), so the step lasts the H-LIP's T. Below 0 it landed early
  # (-0.01: after 0.276 s of 0.3) and the robot walked 25 % slow.
  swing_z_end_m: 0.0
  pitch_desired_rad: 0.0
  touchdown_min_phase: 0.5     # swing contact accepted from this fraction of t_ssp
  step_timeout_phase: 1.5      # stance switches anyway at this fraction (late touchdown)
  # A closed swing switch counts only with the foot at most this high above the stance foot (by
  # the encoders and the pitch) and after it was seen open in the step: a switch stuck closed or
  # chattering in the air ends no step. Touchdowns measured on rigid ground and pebbles: -0.006
  # to +0.008 m (docs/controller.md).
  touchdown_switch_height_max_m: 0.015
  # After the planned end, a foot this far above its descending target is held by the ground: a
  # touchdown without the switch (a switch stuck open), instead of pressing on to the timeout.
  touchdown_blocked_margin_m: 0.01
  late_descent_mps: 0.2        # after t_ssp the swing target keeps descending at this speed
  # Step-time adaptation: when the step law asks for a step longer than step_time_adapt_above_m
  # at t_ssp, the step in progress ends earlier, at the latest time (>= step_time_min_s) whose
  # planned step is within it: the capture point runs away as e^(omega t), so landing sooner
  # needs a shorter step. It took 5 N pushes from 0-4 of 4 runs walked to 8 of 8
  # (docs/disturbances.md, "Surviving pushes"); walking unpushed (0.055 m steps at 0.2 m/s)
  # never asks for it.
  step_time_adaptation: true
  step_time_min_s: 0.18        # shortest swing; the hips already saturate at 12 V in it
  step_time_adapt_above_m: 0.2

ik:
  max_iterations: 10
  tolerance: 1.0e-7            # max |y - y_des| (m, rad)
  max_step_rad: 0.5
  damping: 1.0e-4               # Levenberg-Marquardt damping, matters only near straight legs

# H-LIP state [p, v] from encoders + IMU: a steady-state Kalman filter with the (rolling-foot)
# LIP as the process model and the kinematic COM position as measurement. The kinematic velocity
# (from the encoder velocity estimate, 7-8 ms late) is too noisy and late to fuse.
estimator:
  lip_filter: true
  # The velocity state v. angular_momentum: the angular momentum about the stance contact point
  # over m z0 (ALIP). Gravity alone changes it (v' = lambda^2 p) and the impact keeps it, while the
  # COM velocity also jumps when the swing leg accelerates; the filter takes the swing leg's
  # centroidal share as a measured input (p' = (v - c) / (1 + rho)). com: the COM velocity, the
  # paper's state (p' = v (1 + rho)^-1, no input); it walked 25-38 % slow (docs/controller.md).
  velocity: angular_momentum
  # The ratio of these two sets the filter's bandwidth, (q/(r dt))^(1/4): 11 Hz here. At 45 Hz
  # (accel 5.0) the filter passed the mm jumps of the kinematic p on grains (the contact point
  # hops between grains, the stance foot micro-slips) through as +-0.3 m/s velocity spikes that
  # the per-tick step planner turned into +-0.1 m swing-target jumps: the falls of docs/terrain.md.
  # (The real kinematic p noise from encoder counts and IMU pitch is nearer 0.5-1 mm.)
  accel_noise_mps2: 0.3          # process noise density on v': how far the robot is from a LIP
  position_noise_m: 0.002        # kinematic p noise (1 sigma)
  fuse_kinematic_velocity: false
  velocity_noise_mps: 0.15       # kinematic v noise (1 sigma), used only when fused
  position_rate_noise_mps: 0.0   # process noise density on p' (m/s per sqrt(Hz))

joint_pd:
  kp_hip_Nm_per_rad: 40.0
  kp_knee_Nm_per_rad: 40.0
  kd_hip_Nms_per_rad: 1.0
  kd_knee_Nms_per_rad: 1.0
  safe_damping_kd_Nms_per_rad: 1.0   # damping gain of the safe state
  gravity_compensation: true
  # Feed forward each motor rotor's inertia torque, J_r N^2 q̈_des (robot.joints.rotor_inertia_kgm2).
  armature_feedforward: true

startup:
  settle_s: 0.3                # standing after touchdown before the weight shift
  weight_shift_s: 1.0          # COM from between the feet to over the first stance foot
  # Where the shift ends: COM x relative to the first stance foot. A little ahead, so that the
  # pendulum starts falling forward: at 0 the swing leg's first swing pushed the pelvis back to
  # -0.057 m/s; at 0.005, -0.021 m/s (rigid_walk, v_des 0.1-0.3).
  start_com_offset_m: 0.005
  start_trigger_m: 0.005       # the first step starts when the measured COM is this close to it
  stop_speed_mps: 0.1          # after a stop request, stand still at a touchdown slower than this
  first_stance: right
  foot_spacing_m: -0.1         # standing (and the last step of a stop): the other foot's x
                               # relative to the stance foot; a point-foot biped stands only
                               # with its feet apart

safety:
  pitch_limit_rad: 0.7
  com_height_min_m: 0.2
  ik_failures_max: 50
  # A failed IK solve whose best iterate misses its targets by at most this (m / rad) is the
  # nearest reachable pose (a long step, a straight leg): commanded, not counted as a failure.
  ik_fallback_error: 0.03
