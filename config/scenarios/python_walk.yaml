# rigid_walk with its controller written in Python (examples/python/hlip_residual.py, through
# `controller.type: python`): the C++ H-LIP called from a Python class every tick, residuals 0.
# It walks exactly as rigid_walk does; what it costs per tick is `stride bench --scenario
# python_walk` (docs/python.md).
scenario:
  name: python_walk
  description: rigid ground, the H-LIP P1 called from a Python controller (v_des 0.2 m/s, T 0.3 s)
  duration_s: 20
  seed: 1
robot:
  include: ../robot/stride.yaml
world:
  include: ../world/default.yaml
rig:
  include: ../rig/default.yaml
controller:
  type: python
  rate_hz: 1000
  module: hlip_residual:HlipResidual
  python_path: [../../examples/python]
  hlip_controller:
    include: ../controller/hlip_walk.yaml
    hlip:
      z0_m: 0.34
      t_ssp_s: 0.3
      orbit: p1
      velocity_desired_mps: 0.2
sim:
  include: ../sim/default.yaml
log:
  include: ../log/default.yaml
