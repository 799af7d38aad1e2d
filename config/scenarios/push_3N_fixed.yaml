# Paper §V-C: rigid-ground walking (rigid_walk's parameters) with a 3 N horizontal push from the
# boom's propeller, switched on at 15 s and held; the fixed H-LIP stepping controller (no adaptation).
include: rigid_walk.yaml
scenario:
  name: push_3N_fixed
  description: 3 N horizontal push from 15 s, fixed H-LIP gains (paper V-C)
  duration_s: 40
controller:
  adaptive:
    enabled: false
    gamma: 0.4
sim:
  disturbances:
    - {propeller: horizontal, type: step, start_s: 15.0, magnitude_N: 3.0}
