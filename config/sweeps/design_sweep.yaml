# Paper §V-D, design evaluation: designs A and B (different thigh-to-shin ratios) on rigid ground
# at desired speeds from -0.3 to 0.3 m/s, stepping in place included. Compare power_mean_W and
# cot per design and speed in table.csv, or with: stride report runs/sweeps/design_sweep
sweep:
  name: design_sweep
  description: designs A and B, rigid ground, -0.3..0.3 m/s (paper V-D)
  scenarios: [design_a, design_b]
  parameters:
    controller.hlip.velocity_desired_mps: [-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3]
  seeds: [1]
  duration_s: 30
