# Paper §V-C: rigid-ground walking (rigid_walk's parameters) with a 3 N horizontal push from the
# boom's propeller, switched on at 15 s and held; adaptive S2S with Gamma = 0.4 I.
include: rigid_walk.yaml
scenario:
  name: push_3N_adaptive
  description: 3 N horizontal push from 15 s, adaptive S2S (Gamma 0.4 I) (paper V-C)
  duration_s: 40
controller:
  adaptive:
    enabled: true
    gamma: 0.4
sim:
  disturbances:
    - {propeller: horizontal, type: step, start_s: 15.0, magnitude_N: 3.0}
