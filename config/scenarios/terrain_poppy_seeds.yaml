# Paper §V-B: walking over the modular track filled with poppy seeds, with the walking parameters
# of the rigid-ground experiment (this file includes rigid_walk.yaml and changes only the track).
include: rigid_walk.yaml
scenario:
  name: terrain_poppy_seeds
  description: poppy seeds blocks along the track, rigid-walk parameters (paper V-B)
  duration_s: 30
sim:
  terrain:
    blocks: [poppy_seeds]
