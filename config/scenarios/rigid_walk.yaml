# Paper §V-A: rigid-ground walking with the H-LIP stepping controller, P1 orbit,
# z0 = 0.34 m, v_des = 0.2 m/s, step period 0.3 s. The paper's controller: no integral action on
# the boom speed (that is the extension of rigid_walk_integrator), so velocity_error_mps grades
# the H-LIP itself.
scenario:
  name: rigid_walk
  description: rigid ground, H-LIP P1, z0 0.34 m, v_des 0.2 m/s, T 0.3 s (paper V-A)
  duration_s: 20
  seed: 1
robot:
  include: ../robot/stride.yaml
world:
  include: ../world/default.yaml
rig:
  include: ../rig/default.yaml
controller:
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
