# The STRIDE benchmark (docs/benchmark.md): every controller below under the same seeded
# conditions -- speed tracking, propeller pushes over force, duration, direction and gait phase,
# the four terrain materials and a roughness ladder, a randomized robot model, and faults --
# scored as success rates with Wilson 95 % intervals.
#   stride evaluate config/benchmarks/stride.yaml [--controllers hlip_adaptive] [--quick]
# Trial k of every cell runs seed seed_base + k (sensor noise, encoder zeros, IMU biases, terrain
# grains); pushes' start times and the randomized models are drawn per cell and trial, the same
# for every controller.
benchmark:
  name: stride
  description: STRIDE benchmark v1 -- speed, pushes, terrains, randomized model, faults
  trials: 40
  seed_base: 1
  quick:
    trials: 2
  controllers:
    - name: hlip_fixed             # the paper's H-LIP step-to-step controller, P1 deadbeat gain
      scenario: rigid_walk
    - name: hlip_adaptive          # the same with the adaptive S2S offset (Gamma = 0.4 I)
      scenario: rigid_walk
      set: {controller.adaptive.enabled: true, controller.adaptive.gamma: 0.4}
    - name: raibert                # the example Raibert-style foot placement (examples/)
      scenario: raibert_walk

  # Rigid ground, each speed for 30 s: tracked within 0.05 m/s over the last half.
  speed:
    duration_s: 30
    speeds_mps: [-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3]
    max_velocity_error_mps: 0.05
    quick: {speeds_mps: [0.0, 0.2]}

  # Propeller pushes while walking at 0.2 m/s: the push starts at a time drawn uniformly over one
  # stride (two 0.3 s steps) after start_s, so over the whole gait phase. Aft and down pushes are
  # the propeller mounted the other way round. A trial succeeds if the robot walks to the end.
  push:
    duration_s: 25
    speed_mps: 0.2
    start_s: 10.0
    phase_window_s: 0.6
    directions: [fore, aft, up, down]
    durations_s: [0.1, 0.3, 1.0, held]
    forces_N: [3, 5, 8, 10, 12]
    quick: {directions: [fore, aft], durations_s: [1.0, held], forces_N: [5]}

  # 60 s on a track of one material (docs/terrain.md), and a ladder of rougher, slipperier
  # pebbles (grain radius and height scaled, friction lowered): walked to the end, within 0.1 m/s.
  terrain:
    duration_s: 60
    speed_mps: 0.2
    max_velocity_error_mps: 0.1
    materials: [poppy_seeds, pebbles, clay_pebbles, chickpeas]
    ladder:
      - {name: pebbles_mu0.4, material: pebbles, friction: 0.4}
      - {name: pebbles_coarse, material: pebbles, grain_radius_m: 0.03, grain_height_m: 0.009,
         friction: 0.45}
      - {name: pebbles_coarse_mu0.4, material: pebbles, grain_radius_m: 0.03,
         grain_height_m: 0.009, friction: 0.4}
      - {name: pebbles_rough, material: pebbles, grain_radius_m: 0.04, grain_height_m: 0.012,
         friction: 0.35}
    quick: {duration_s: 20, materials: [pebbles], ladder: []}

  # A different robot per trial: the simulated plant's masses, inertias, COMs, link lengths and
  # motors drawn from these ranges while the controller keeps the nominal description (the
  # armature and friction range spans the simulation's sensitivity study, 0-2x). Walked to the
  # end, within 0.1 m/s of 0.2 m/s.
  mismatch:
    duration_s: 30
    speed_mps: 0.2
    max_velocity_error_mps: 0.1
    ranges:
      mass_scale: [0.85, 1.15]
      inertia_scale: [0.8, 1.2]
      com_offset_m: 0.01
      link_length_scale: [0.97, 1.03]
      motor_constant_scale: [0.9, 1.1]
      rotor_inertia_scale: [0.0, 2.0]
      coulomb_friction_scale: [0.0, 2.0]
      latency_s: [0.0, 0.006]
    quick: {duration_s: 20}

  # One injected fault per cell at 10 s while walking at 0.2 m/s (sim.faults, docs/simulation.md
  # "Fault injection"). A trial passes when the stack recovered (walked on, tracking its speed)
  # or reached the safe state within 50 ms of the fault being detectable (the summary's
  # faults.handled); walking on with nonsense never passes.
  faults:
    duration_s: 20
    speed_mps: 0.2
    cases:
      - {name: encoder_glitch, set: {sim.faults: "[{type: encoder_glitch, joint: right_knee, start_s: 10.0, counts: 300}]"}}
      - {name: encoder_lost_counts, set: {sim.faults: "[{type: encoder_lost_counts, joint: left_hip, start_s: 10.0, duration_s: 1.0, fraction: 0.5}]"}}
      - {name: imu_dropout_pelvis, set: {sim.faults: "[{type: imu_dropout, imu: pelvis, start_s: 10.0, duration_s: 0.5}]"}}
      - {name: imu_dropout_boom, set: {sim.faults: "[{type: imu_dropout, imu: boom, start_s: 10.0, duration_s: 0.5}]"}}
      - {name: imu_nan, set: {sim.faults: "[{type: imu_nan, imu: pelvis, start_s: 10.0, duration_s: 0.1}]"}}
      - {name: imu_gyro_bias_step, set: {sim.faults: "[{type: imu_bias, imu: pelvis, start_s: 10.0, gyro_radps: 0.05}]"}}
      - {name: imu_accel_bias_step, set: {sim.faults: "[{type: imu_bias, imu: pelvis, start_s: 10.0, accel_mps2: [0.5, 0.0, 0.0]}]"}}
      - {name: contact_stuck_closed, set: {sim.faults: "[{type: contact_stuck, foot: right, start_s: 10.0, duration_s: 1.0, state: closed}]"}}
      - {name: contact_stuck_open, set: {sim.faults: "[{type: contact_stuck, foot: left, start_s: 10.0, duration_s: 1.0, state: open}]"}}
      - {name: contact_bounce, set: {sim.faults: "[{type: contact_bounce, foot: right, start_s: 10.0, duration_s: 2.0, rate_hz: 50, pulse_s: 0.002}]"}}
      - {name: link_loss_20pct, set: {sim.faults: "[{type: link_loss, start_s: 10.0, duration_s: 2.0, fraction: 0.2}]"}}
      - {name: link_delay_20ms, set: {sim.faults: "[{type: link_delay, start_s: 10.0, duration_s: 2.0, delay_s: 0.02}]"}}
      - {name: controller_stall, set: {sim.faults: "[{type: controller_stall, start_s: 10.0, duration_s: 0.1}]"}}
      - {name: controller_dead, set: {sim.faults: "[{type: controller_dead, start_s: 10.0}]"}}
