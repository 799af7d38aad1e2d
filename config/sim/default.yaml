# MuJoCo simulation settings (physics numerics, sensors as reported, the start sequence).
physics:
  timestep_s: 0.0005          # 2 kHz physics; the joint servo runs every 2nd step (motors.servo_rate_hz)
  integrator: Euler           # implicit in joint damping, which carries the motors' back-EMF
  solver: PGS
  iterations: 50                # gravity: the world's (world.gravity_mps2)
floor:
  friction_overrides_foot: false  # false: the foot's friction (robot description) applies
  friction: 1.0
  solref: [0.02, 1.0]             # MuJoCo defaults: contact time constant (s), damping ratio
  solimp: [0.9, 0.95, 0.001, 0.5, 2.0]
sensors:
  noise: true                     # false: exact sensors (no noise); still quantized and filtered
  ideal_joint_sensing: false      # true: exact joint angles/velocities (debugging, teaching)
  # Firmware joint velocity: difference over a window of servo samples, then a low-pass.
  encoder_velocity_window_samples: 10   # 10 ms at 1 kHz: one encoder count is 0.3 rad/s
  encoder_velocity_cutoff_hz: 100
  # The IMUs' gyro full-scale ranges (250 | 500 | 1000 | 2000), as hw.i2c.pelvis_imu / boom_imu
  # set the chips: a reading saturates there, and the host faults beyond 98 % of it.
  pelvis_gyro_range_dps: 500
  boom_gyro_range_dps: 250
motors:
  bus_voltage_V: 12.0
  servo_limit_margin_rad: 0.2     # servo falls back to damping this far past a joint limit
  # The joint servo's rate (the motor-controller firmware's loop: 1 kHz, the same integer servo,
  # docs/firmware.md); voltages hold in between. Must divide the physics rate.
  servo_rate_hz: 1000
  # The host <-> motor-controller link (the firmware's STRIDE_FW_LINK_HZ, docs/firmware.md): a
  # command is taken and the joints are reported once per link period; in between the servo
  # extrapolates q_des with qd_des. Must divide the control rate.
  link_rate_hz: 500
  # Time from the observation the controller used to the servo applying its command, in whole
  # control periods: the telemetry frame's transport, the host's wait for its next cycle, the
  # command's transport, the firmware's wait for its next servo tick. The hardware's command ->
  # acknowledgement round trip is p50 3.74 ms, p99 4.08 ms (docs/hardware.md, hw_simavr_test);
  # it also holds the command's wait for the next telemetry slot (0 or 1 ms at the 500 Hz link,
  # 0.5 ms on average), which is not on this path: 3.74 - 0.5 = 3.2 ms -> 3 periods. Measured in
  # simavr over a pty, so without the USB-serial bridge: the robot's can only be longer.
  link_latency_s: 0.003
  # The firmware's 20 kHz PWM applies the servo's duty in whole 1/800 periods (pwm_duty.h, the
  # same function): 1.25e-3 duty = 15 mV at 12 V.
  pwm_duty_quantization: true
  safe_damping_kd_Nms_per_rad: 1.0  # the host's stop command (hw.safety.stop_damping_kd_Nms_per_rad)
  # The motor controller's command watchdog (hw.firmware.watchdog_timeout_ms, the firmware's
  # safety.h, the same source): armed and no command for this long -> fault latched, motors braked
  # until the next Arm; the host sees the fault in the next telemetry frame.
  watchdog_timeout_ms: 50
# The host's fault checks, the ones HardwareRobot latches a fault on (src/sensing/host_checks.hpp),
# with config/hw/default.yaml's values (sim_faults_test keeps them equal). A latched fault: link_ok
# false (the controller goes to its safe state) and the host's stop command from then on.
host_checks:
  max_joint_speed_radps: 30.0     # hw.safety.max_joint_speed_radps: faster = implausible
  joint_range_margin_rad: 0.5     # hw.safety.joint_range_margin_rad: beyond range + this = implausible
  imu_max_failed_reads: 3         # hw.i2c.imu_max_failed_reads: failed reads in a row = IMU lost
fall_height_m: 0.15               # pitch axis below this height: collapsed
start:                            # the operator's hands
  hold_s: 0.5                     # held still in the air
  clearance_m: 0.02               # foot clearance (straight legs) while held
  lower_speed_mps: 0.1
  release_delay_s: 0.1            # x and pitch let go this long after the first foot contact

# Modular rough terrain (docs/terrain.md). blocks: the fillings in track order; [] = rigid floor.
terrain:
  blocks: []
  start_x_m: 0.4                  # the robot starts on the rigid floor at x = 0
  block_length_m: 0.5             # one printed terrain block
  depth_m: 0.05                   # depth of a block; the track's surface is level at z = 0
  connector_length_m: 0.05        # rigid connector block between fillings
  repeat: 12                      # the sequence repeats this often (12 x 0.55 m = 6.6 m of track)
  width_m: 0.12
  materials:
    include: ../terrain/materials.yaml

# Scheduled pushes on the disturbance rig's propellers (the rig itself: config/rig/default.yaml,
# docs/disturbances.md): {propeller: horizontal|vertical, type: step|ramp|pulse|random, start_s,
# magnitude_N, + end_s (ramp, random), duration_s (pulse), period_s (random)}. A push the rig
# cannot make (beyond its thrust curve, alone or with the schedules it overlaps on the same
# propeller, or against the propeller's mounting) is refused. From the command line:
# --set 'sim.disturbances=[{...}]' or --push fore:3@15/0.2.
disturbances: []

# Injected faults (docs/simulation.md, "Fault injection"); [] = none. Each entry has a type and
# start_s (s), plus its type's keys:
#   encoder_glitch       joint, counts (the counter jumps by this many, signed, and stays off)
#   encoder_lost_counts  joint, duration_s, fraction (each edge missed with this probability)
#   imu_dropout          imu (pelvis | boom), duration_s (every read fails)
#   imu_nan              imu, duration_s (reads are NaN)
#   imu_bias             imu, gyro_radps and/or accel_mps2 [x, y, z] (pelvis only), optional
#                        duration_s (default: to the end of the run)
#   contact_stuck        foot (right | left), duration_s, state (open | closed)
#   contact_bounce       foot, duration_s, rate_hz (mean pulses per second), pulse_s (longest pulse)
#   link_loss            duration_s, fraction (of the command frames lost)
#   link_delay           duration_s, delay_s (extra latency, whole control periods, <= 0.5 s)
#   controller_stall     duration_s (no command frames)
#   controller_dead      (no command frames from start_s on)
# joint: right_hip | right_knee | left_hip | left_knee. E.g.
#   faults: [{type: encoder_glitch, joint: right_knee, start_s: 4.0, counts: 200}]
faults: []

# How the simulated robot differs from the `robot` section, which the controller and the firmware's
# servo constants keep (docs/benchmark.md, model mismatch): per body a mass and inertia factor and
# a COM offset (m, body frame); link-length factors of both legs; the motors' torque/back-EMF
# constant, rotor inertia and gearbox friction factors. The defaults make the plant the description.
model_error:
  bodies:
    pelvis: {mass_scale: 1.0, inertia_scale: 1.0, com_offset_m: [0.0, 0.0, 0.0]}
    right_thigh: {mass_scale: 1.0, inertia_scale: 1.0, com_offset_m: [0.0, 0.0, 0.0]}
    right_shin: {mass_scale: 1.0, inertia_scale: 1.0, com_offset_m: [0.0, 0.0, 0.0]}
    left_thigh: {mass_scale: 1.0, inertia_scale: 1.0, com_offset_m: [0.0, 0.0, 0.0]}
    left_shin: {mass_scale: 1.0, inertia_scale: 1.0, com_offset_m: [0.0, 0.0, 0.0]}
  thigh_length_scale: 1.0
  shin_length_scale: 1.0
  motor_constant_scale: 1.0
  rotor_inertia_scale: 1.0
  coulomb_friction_scale: 1.0
