# Terrain fillings of the paper's track (§II-A: "poppy seeds are granular and soft, while pebbles
# are relatively large and slippery. Clay pebbles are of the same size as pebbles but with rougher
# surfaces, whereas chickpeas have similar roughness with smaller diameters").
# Each is a rigid-floor block topped by a seeded layer of grains (a height field) with its own
# contact physics. The reasoning behind every number is in docs/terrain.md.
#   friction: sliding friction against the printed foot
#   solref: [time constant s, damping ratio]   soft contact: larger = softer, sinks and slips more
#   solimp: [dmin, dmax, width m, midpoint, power]   impedance ramps from dmin to dmax over width
#   grain_radius_m / grain_height_m: footprint radius of one grain and how far it stands out of the
#   filling (the block is filled to the brim, level with the rigid floor)
poppy_seeds:
  friction: 0.8
  solref: [0.03, 1.0]
  solimp: [0.7, 0.95, 0.005, 0.5, 2.0]
  grain_radius_m: 0.0006
  grain_height_m: 0.0  # 1 mm seeds: no geometry worth a contact, only a soft layer
pebbles:
  friction: 0.5   # the slipperiest of the four: smooth stone on printed PLA (docs/terrain.md)
  solref: [0.02, 1.0]
  solimp: [0.9, 0.95, 0.001, 0.5, 2.0]
  grain_radius_m: 0.02
  grain_height_m: 0.006
clay_pebbles:
  friction: 0.9
  solref: [0.04, 1.0]
  solimp: [0.8, 0.95, 0.004, 0.5, 2.0]
  grain_radius_m: 0.018
  grain_height_m: 0.006
chickpeas:
  friction: 0.8
  solref: [0.04, 1.0]
  solimp: [0.8, 0.95, 0.004, 0.5, 2.0]
  grain_radius_m: 0.0045
  grain_height_m: 0.006
