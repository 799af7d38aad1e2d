# Paper §V-D: rigid-ground walking of design B (config/robot/design_b.yaml), the
# rigid-walk controller; config/sweeps/design_sweep.yaml runs it over speeds -0.3..0.3 m/s.
include: rigid_walk.yaml
scenario:
  name: design_b
  description: design B (thigh/shin 0.86), rigid ground (paper V-D)
  duration_s: 30
robot:
  include: ../robot/design_b.yaml
