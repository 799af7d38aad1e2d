# Design A: short thigh, long shin (thigh/shin 0.53).
# Design variant for the design-evaluation experiment (paper §V-D): the stock robot with a
# different thigh-to-shin ratio (thigh 0.144 m, knee-to-foot 0.271 m, total leg length
# kept at 0.415 m so the walking height z0 = 0.34 m stays reachable). Swapping goBILDA channel
# lengths moves the link COMs along the link and scales the bending inertias by the length
# squared; masses are kept (the paper gives no numbers; these are our assumption).
include: stride.yaml
name: design_a
legs:
  right:
    thigh: {com_m: [0.0011327, -0.038539, -0.0709886], inertia_kgm2: [0.000189911, 0.000183637, 0.00016407, 0, 0, 0]}
    knee_position_m: [0, -0.0153, -0.144]
    shin: {com_m: [0.0011432, -0.027083, -0.0926734], inertia_kgm2: [0.000128913, 0.000130176, 3.7864e-05, 0, 0, 0]}
    foot_center_m: [-0.0025, -0.0232, -0.271]
  left:
    thigh: {com_m: [0.0010867, 0.038493, -0.0709886], inertia_kgm2: [0.000190308, 0.000183328, 0.00016396, 0, 0, 0]}
    knee_position_m: [0, 0.0153, -0.144]
    shin: {com_m: [0.001146, 0.02848, -0.0926657], inertia_kgm2: [0.000128901, 0.000130176, 3.7864e-05, 0, 0, 0]}
    foot_center_m: [-0.0025, 0.0232, -0.271]
