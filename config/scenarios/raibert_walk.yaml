# The tutorial's example controller (docs/tutorials/write-a-controller.md) on rigid ground:
# Raibert-style foot placement, v_des = 0.2 m/s, T = 0.3 s.
scenario:
  name: raibert_walk
  description: rigid ground, example Raibert-style foot placement, v_des 0.2 m/s, T 0.3 s
  duration_s: 20
  seed: 1
robot:
  include: ../robot/stride.yaml
world:
  include: ../world/default.yaml
rig:
  include: ../rig/default.yaml
controller:
  include: ../controller/raibert_walk.yaml
sim:
  include: ../sim/default.yaml
