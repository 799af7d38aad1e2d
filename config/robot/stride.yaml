# STRIDE robot description: the single source of truth for the model library, the generated MJCF,
# the simulation's motor and sensor models, and (later) the firmware's limits.
#
# Frames and units: SI, radians. x forward along the track, z up, y to the robot's left.
# All joint axes are +y (pitch-positive rotates a hanging foot backward, as MuJoCo's +y rotation).
# Joint zero = straight legs hanging down. Positions are of the child frame in its parent frame.
#
# Sources: masses, COMs, inertias and geometry are the upstream MJCF
# (well-robotics/STRIDE ba9b1f0, description/model/planarBiped/STRIDE.xml), re-expressed in a pelvis frame whose origin is the
# boom pitch axis: upstream's hinge sits at (-0.02, 0, -0.022) in its pelvis frame, so every
# pelvis-frame point below is upstream's point minus that offset (e.g. pelvis COM
# (-0.026461, 0.0042068, -0.046589) - (-0.02, 0, -0.022) = (-0.006461, 0.0042068, -0.024589)).
name: stride

pelvis:
  mass_kg: 1.5566
  com_m: [-0.006461, 0.0042068, -0.024589]
  # Inertia about the COM in the pelvis frame: [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] (kg m^2).
  inertia_kgm2: [1.2868e-3, 6.588e-4, 1.0812e-3, 1.3256e-7, 6.9038e-7, -1.9643e-9]
  imu_position_m: [0.02, 0.0, 0.022]   # upstream's pelvis origin, where its IMU site is

legs:
  right:
    hip_position_m: [-0.0065, -0.014, -0.0475]     # upstream (-0.0265, -0.014, -0.0695)
    thigh:
      mass_kg: 0.59051
      com_m: [0.0011327, -0.038539, -0.08282]
      inertia_kgm2: [2.5849e-4, 2.4995e-4, 1.6407e-4, 0.0, 0.0, 0.0]
    knee_position_m: [0.0, -0.0153, -0.168]         # thigh length 0.168 m
    shin:
      mass_kg: 0.20666
      com_m: [0.0011432, -0.027083, -0.084517]
      inertia_kgm2: [1.0722e-4, 1.0827e-4, 3.7864e-5, 0.0, 0.0, 0.0]
    foot_center_m: [-0.0025, -0.0232, -0.24714861]  # knee to foot-disc centre 0.2471 m
  left:
    hip_position_m: [-0.0065, 0.014, -0.0475]
    thigh:
      mass_kg: 0.59051
      com_m: [0.0010867, 0.038493, -0.08282]
      inertia_kgm2: [2.5903e-4, 2.4953e-4, 1.6396e-4, 0.0, 0.0, 0.0]
    knee_position_m: [0.0, 0.0153, -0.168]
    shin:
      mass_kg: 0.20666
      com_m: [0.001146, 0.02848, -0.08451]
      inertia_kgm2: [1.0721e-4, 1.0827e-4, 3.7864e-5, 0.0, 0.0, 0.0]
    foot_center_m: [-0.0025, 0.0232, -0.24714861]

foot:
  radius_m: 0.03          # 3D-printed curved foot: a disc in the sagittal plane
  friction: 1.0           # sliding friction coefficient of the foot material

# The boom (four-bar linkage on a fixed base) is modelled as three planar DOFs of the pitch axis:
# x slide (along the track), z slide (height of the pitch axis), pitch hinge. Left out: the circular
# path (radius below), the four-bar's own mass and inertia and its counterweights; the
# armature terms below are where a measured effective boom mass goes.
boom:
  radius_m: 1.30                 # pivot to robot, upstream BAR_LENGTH; boom IMU rate -> speed
  x_damping_Ns_per_m: 2.0        # bearing friction, upstream MJCF
  z_damping_Ns_per_m: 1.0
  pitch_damping_Nms_per_rad: 0.0
  x_armature_kg: 0.0             # effective boom mass along x (not measured yet)
  z_armature_kg: 0.0
  z_range_m: [0.09, 0.59]        # upstream slide range -0.35..0.15 around a 0.438 m pivot height
  pitch_range_rad: [-1.5, 1.5]

joints:
  # Upstream firmware set-point clamps (checkBound), hardware convention.
  hip:
    range_rad: [-1.7, 1.7]
  knee:
    range_rad: [-1.7, 2.2]
  # Gearbox and motor friction at the joint, beyond the back-EMF. The datasheet's no-load point
  # (0.25 A at 84 rpm, 12 V) is friction: with no load the motor's torque k_t N I_nl only
  # overcomes it, so tau_f(8.80 rad/s) = 0.998 N m/A x 0.25 A = 0.249 N m at the joint (without
  # it the motor model would run free at 12 / 1.327 = 9.04 rad/s and 0 A, not the datasheet's
  # 8.80 rad/s and 0.25 A). One voltage point cannot split it into Coulomb and viscous parts;
  # brush and bearing friction depend little on speed, so all of it is Coulomb (all viscous would
  # be 0.249 / 8.80 = 0.028 N m s/rad, 3 % of the back-EMF damping). docs/simulation.md, "Motors".
  viscous_damping_Nms_per_rad: 0.0
  coulomb_friction_Nm: 0.249
  # Motor rotor inertia (kg m^2, motor side; x N^2 = x 5069 at the joint). goBILDA does not
  # publish it; estimated from the motor class (docs/simulation.md, "Motors"): a 37 mm-can
  # iron-core brushed motor has an armature of ~24 mm diameter and 60-90 g, J = m r^2 / 2 =
  # 3.6e-6 .. 8.5e-6 kg m^2, i.e. 0.018 .. 0.043 kg m^2 at the joint -- as much as a whole leg
  # about its hip (0.018). 5e-6 (70 g at 12 mm radius) gives 0.025 kg m^2 at the joint.
  rotor_inertia_kgm2: 5.0e-6

# goBILDA 5203-2402-0071 Yellow Jacket planetary gearmotor (71.2:1), datasheet values at 12 V.
# The electrical constants are derived from these in code (model/robot_description.cpp):
#   R       = V / I_stall                            = 12 / 9.2              = 1.3043 ohm
#   k_t N   = tau_stall / I_stall                    = 9.1790 / 9.2          = 0.99772 N m / A
#   k_e N   = (V - I_noload R) / omega_noload        = (12 - 0.25 R) / 8.7965 = 1.3271 V s / rad
#   omega_noload = 84 rpm * 2 pi / 60 = 8.7965 rad/s;  tau_stall = 93.6 kg cm * 9.80665 / 100.
# k_e N > k_t N because the no-load point includes gearbox friction; the motor map uses each where
# it belongs (paper eq. 11: V = k_e N w + I R, tau/N = k_t I). Back-EMF damping at the joint
# (k_t N)(k_e N)/R = 1.015 N m s/rad.
motor:
  gear_ratio: 71.2
  voltage_nominal_V: 12.0
  no_load_speed_rpm: 84.0
  no_load_current_A: 0.25
  stall_torque_kgcm: 93.6
  stall_current_A: 9.2
  duty_max: 1.0                      # VNH5019 duty limit used by the servo

# Sensors. Noise is 1 sigma per sample; a *_bias_std / *_offset_std is the 1-sigma spread of a
# constant error the simulation draws once per seed (docs/simulation.md, "Fidelity").
sensors:
  encoder_counts_per_rev: 1993.6     # goBILDA: 28 counts/motor rev x 71.2, quadrature 4x
  # Zero after `stride hw calibrate` (docs/hardware.md: legs held straight down by hand, then
  # SetZero): lining a 0.168 m thigh or shin up by eye to about 1 mm is 6 mrad; the counter's
  # quantization (1 count = 2 pi / 1993.6 = 3.15 mrad, uniform: 0.9 mrad) adds little.
  # Gearbox backlash between the motor-side encoder and the output is not included.
  encoder_zero_offset_std_rad: 0.006
  contact_switch:
    force_threshold_N: 2.0           # upstream sim used touch > 2 N
    debounce_s: 0.004
    # Chatter after each make and break. Microswitch datasheets (e.g. Omron D2F, SS) give bounce
    # up to 5 ms; a snap-action switch pressed by a foot is typically 1-3 ms: 2 ms assumed.
    bounce_s: 0.002
  pelvis_imu:
    gyro_noise_radps: 0.005          # ICM-20948 0.015 dps/sqrt(Hz) over ~200 Hz bandwidth
    accel_noise_mps2: 0.03           # 230 ug/sqrt(Hz) over ~200 Hz
    # The chip's digital low-passes as hw.i2c.pelvis_imu configures them (ICM-20948 datasheet,
    # tables 16 and 18): GYRO_DLPFCFG 7, 361.4 Hz; ACCEL_DLPFCFG 3, 50.4 Hz. The gyro's is the
    # widest because the pitch follows it: at 196.6 Hz (0.8 ms lag) the H-LIP walked 0.015 m/s
    # off in place, at 51 Hz 0.05 m/s (docs/simulation.md).
    gyro_lowpass_hz: 361.4
    accel_lowpass_hz: 50.4
    # Left after the host's start-up calibration (hw.gyro_calibration: the mean of 200 samples
    # over 1 s, robot still): 0.005 / sqrt(200) = 3.5e-4 rad/s. The datasheet's +-5 dps initial
    # zero-rate offset is what the calibration removes; its drift over temperature during a run
    # is not included.
    gyro_bias_std_radps: 3.5e-4
    # The accelerometer's zero-g offset after a level calibration, 5 mg on x and y, 8 mg on z: a
    # tenth of the ICM-20948 datasheet's initial tolerance (+-50 mg x/y, +-80 mg z). x sets the
    # pitch's bias (5 mg = 5 mrad). `stride hw calibrate` does not level-calibrate the
    # accelerometer yet (docs/simulation.md, "Fidelity": the uncalibrated spread and its effect).
    accel_bias_std_mps2: [0.049, 0.049, 0.078]
  boom_imu:                          # the same chip; its gyro z is the yaw rate
    gyro_noise_radps: 0.005
    gyro_bias_std_radps: 3.5e-4      # the same start-up calibration as the pelvis IMU's
  # What the host makes of the IMUs (sensing/estimators.hpp), on the robot and in the simulation.
  # kp: the accelerometer's weight (crossover kp / 2 pi = 0.08 Hz). While walking the gate keeps
  # more of the stride's forward-accelerating part than of its impacts, so the accelerometer's
  # pitch is biased and noisy; a lower kp trusts the gyro longer. Measured on the simulated IMU
  # through this filter (rigid_walk, 20 s, seeds 1 and 2, pitch minus the true pitch after 2 s):
  # kp 2.0: RMS 0.060 rad, max 0.13 rad, velocity error 0.05 m/s; kp 0.5: RMS 0.043 rad, max
  # 0.067 rad, velocity error 0.008 m/s. Both have a mean of about -0.04 rad (the gate's bias).
  orientation_filter:              # pelvis pitch: planar Mahony (PI complementary) filter
    # The accelerometer corrects slowly (20 s time constant): walking shakes the pelvis at the
    # step rate, and the correction's share of that is pitch error (kp / (2 pi 3.3 Hz) x a_x / g:
    # +-0.005 rad at kp 0.5), which the H-LIP turned into 0.04 m/s of speed error. The gyro, whose
    # bias the start-up calibration removes, carries the rest; ki = kp^2 / 4 (critically damped)
    # tracks what is left of that bias.
    kp_per_s: 0.05
    ki_per_s2: 0.000625
    # Use the accelerometer only when | |a| - g | < this: against saturated (the 4 g range) or
    # broken samples. A tight gate (2.0) kept some phases of each step and biased the pitch by
    # -0.039 rad while walking (docs/simulation.md).
    accel_gate_mps2: 20.0
  boom_speed_lowpass_hz: 20.0      # low-pass on boom radius x yaw rate
