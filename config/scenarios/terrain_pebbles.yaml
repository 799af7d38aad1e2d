# Paper §V-B: walking over the modular track filled with pebbles, with the walking parameters
# of the rigid-ground experiment (this file includes rigid_walk.yaml and changes only the track).
include: rigid_walk.yaml
scenario:
  name: terrain_pebbles
  description: pebbles blocks along the track, rigid-walk parameters (paper V-B)
  duration_s: 30
sim:
  terrain:
    blocks: [pebbles]
