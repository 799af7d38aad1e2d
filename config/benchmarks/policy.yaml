# The learned residual policy (examples/policies/residual_push.json, controller.type
# hlip_policy) beside the plain H-LIP it corrects and the adaptive one, on the cells it was trained for -- held pushes
# fore -- and on what it must not spoil: walking without a push, an aft push, a 1 s pulse.
#   stride evaluate config/benchmarks/policy.yaml --jobs 2     (docs/tutorials/train-a-policy.md)
benchmark:
  name: policy
  description: learned step residual vs the plain H-LIP, held and 1 s pushes at 0.2 m/s
  trials: 40
  seed_base: 1
  quick:
    trials: 2
  controllers:
    - name: hlip_fixed
      scenario: rigid_walk
    - name: hlip_adaptive          # the same with the adaptive S2S offset (Gamma = 0.4 I)
      scenario: rigid_walk
      set: {controller.adaptive.enabled: true, controller.adaptive.gamma: 0.4}
    - name: residual_policy
      scenario: policy_walk
  speed:
    duration_s: 30
    speeds_mps: [0.2]
    max_velocity_error_mps: 0.05
  push:
    duration_s: 25
    speed_mps: 0.2
    start_s: 10.0
    phase_window_s: 0.6
    directions: [fore, aft]
    durations_s: [1.0, held]
    forces_N: [5, 8, 10]
    quick: {forces_N: [8]}
