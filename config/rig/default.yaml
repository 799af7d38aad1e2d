# The disturbance rig (docs/disturbances.md): two propellers on the boom, one thrusting along the
# track and one vertically, each a brushless motor on a DShot ESC driven by the Arduino Uno
# (firmware/disturbance). One description for the simulated rig (`stride sim`) and the real one
# (`stride node propellers`, which reads this file): a push in simulation sends the throttle the
# Uno sends. Every scenario runs with this rig unless it names its own `rig:` section.

# DShot throttle -> thrust, piecewise linear through these points: throttle whole DShot values,
# 48..2047 increasing (0..47 are DShot commands), thrust in gram-force, non-decreasing. The
# propeller firmware takes 2..8 points. Default: upstream's linear map, 0 to 1271.51 gf at full
# throttle (stride-upstream.md §6.6); replace it with a measured curve when you have one.
thrust_curve:
  - {throttle: 48, thrust_gf: 0.0}
  - {throttle: 2047, thrust_gf: 1271.51}
# direction: +1 thrusts along +x (horizontal) / +z (vertical), -1 mounted the other way round.
# time_constant_s: first-order spin-up lag (an assumed value for a 2207 motor, 5" propeller).
horizontal: {direction: 1, time_constant_s: 0.05}
vertical: {direction: 1, time_constant_s: 0.05}
