# Walking speed sweep on rigid ground: the H-LIP controller's desired speed from -0.1 to 0.2 m/s,
# two seeds each (sensor noise differs per seed). Run: stride sweep config/sweeps/example_speeds.yaml
sweep:
  name: example_speeds
  description: rigid_walk at four desired speeds, two seeds
  scenarios: [rigid_walk]             # names under config/scenarios/ or paths relative to this file
  parameters:                         # cartesian grid over dotted keys of the resolved scenario tree
    controller.hlip.velocity_desired_mps: [-0.1, 0.0, 0.1, 0.2]
  seeds: [1, 2]
  duration_s: 20                      # optional: overrides scenario.duration_s
