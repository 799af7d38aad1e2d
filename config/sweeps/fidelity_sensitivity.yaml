# How much the simulation's fidelity items move the walk (docs/simulation.md, "Sensitivity"):
# rotor inertia (MuJoCo armature) and gearbox Coulomb friction at 0, 1 and 2 times their defaults
# (5e-6 kg m^2 at the motor, 0.249 N m), link latency 0, 1 and 3 ms (the default). Sweeps are
# cartesian grids, so every combination runs (27 x 2 seeds, 20 s each); the one-factor-at-a-time
# rows are the cells where the other two keys hold their defaults. Two seeds each (sensor noise,
# biases and bounce differ per seed). Run: stride sweep config/sweeps/fidelity_sensitivity.yaml
sweep:
  name: fidelity_sensitivity
  description: rigid_walk, armature x0/x1/x2, Coulomb friction x0/x1/x2, link latency 0/1/3 ms
  scenarios: [rigid_walk]
  parameters:
    robot.joints.rotor_inertia_kgm2: [0.0, 5.0e-6, 1.0e-5]
    robot.joints.coulomb_friction_Nm: [0.0, 0.249, 0.498]
    sim.motors.link_latency_s: [0.0, 0.001, 0.003]
  seeds: [1, 2]
  duration_s: 20
