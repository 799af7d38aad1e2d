# Paper §V-B: walking over the modular track filled with clay pebbles, with the walking parameters
# of the rigid-ground experiment (this file includes rigid_walk.yaml and changes only the track).
include: rigid_walk.yaml
scenario:
  name: terrain_clay_pebbles
  description: clay pebbles blocks along the track, rigid-walk parameters (paper V-B)
  duration_s: 30
sim:
  terrain:
    blocks: [clay_pebbles]
