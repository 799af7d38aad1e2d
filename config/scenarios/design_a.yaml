# Paper §V-D: rigid-ground walking of design A (config/robot/design_a.yaml), the
# rigid-walk controller; config/sweeps/design_sweep.yaml runs it over speeds -0.3..0.3 m/s.
include: rigid_walk.yaml
scenario:
  name: design_a
  description: design A (thigh/shin 0.53), rigid ground (paper V-D)
  duration_s: 30
robot:
  include: ../robot/design_a.yaml
