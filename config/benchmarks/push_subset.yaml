# The push battery's fore/aft, 1 s and held cells at 5-10 N: the file behind the before/after table
# of docs/disturbances.md ("Surviving pushes"), 8 trials, a few minutes on two cores.
#   stride evaluate config/benchmarks/push_subset.yaml --jobs 2
benchmark:
  name: push_subset
  description: fore/aft pushes, 1 s and held, 5-10 N, while walking at 0.2 m/s
  trials: 8
  seed_base: 1
  controllers:
    - name: hlip_fixed
      scenario: rigid_walk
    - name: hlip_adaptive
      scenario: rigid_walk
      set: {controller.adaptive.enabled: true, controller.adaptive.gamma: 0.4}
  push:
    duration_s: 25
    speed_mps: 0.2
    start_s: 10.0
    phase_window_s: 0.6
    directions: [fore, aft]
    durations_s: [1.0, held]
    forces_N: [5, 6, 8, 10]
