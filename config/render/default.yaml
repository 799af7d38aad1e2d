# Pictures of a run: offscreen video (stride sim --video, stride render) and the live window
# (stride view). Rendering never changes the simulation, so none of this is in a run's
# config.yaml. Override with --set render.<key>=... / --set viewer.<key>=... (docs/viewer.md).
render:
  width_px: 640                 # video frame size (even: yuv420p needs it); --video-size WxH
  height_px: 480
  fps: 30                       # video frame rate; a frame every 1/fps of simulated time; --fps N
  camera:                       # a side view that follows the boom's x along the track
    distance_m: 1.5             # from the look-at point
    elevation_rad: -0.15        # negative: looking slightly down
    azimuth_rad: 1.5708         # pi/2: looking along +y, x runs left to right
    lookat_height_m: 0.22       # look-at point above the floor (fixed, so the view does not bob)
    lookat_ahead_m: 0.0         # look-at point ahead of the pitch axis along x
  shadows: false                # off: llvmpipe renders ~3x faster (docs/viewer.md)
  reflections: false            # only reflective materials show it (the generated floor is not)
  multisamples: 4               # anti-aliasing samples per pixel (0: off, faster on llvmpipe)
  overlay: true                 # time, state, stance, speeds, step length, push in the corner
  speed_filter_s: 0.3           # time constant of the shown actual speed (the boom speed ripples each step)
  force_arrow:                  # propeller (and viewer push) force on the pelvis
    scale_m_per_N: 0.05         # arrow length per newton
    width_m: 0.012
    min_force_N: 0.05           # smaller forces draw no arrow
  video:
    codec: libx264              # libx264 or mpeg4 (both in Debian's ffmpeg)
    crf: 23                     # libx264 quality (lower = better, bigger)
    mpeg4_quality: 4            # mpeg4 -q:v (1 best .. 31)
viewer:
  width_px: 960                 # window size
  height_px: 720
  font_scale_percent: 150       # overlay text size: 50, 100, 150, 200, 250 or 300
  frame_hz: 60                  # how often the window is redrawn (wall clock) at most
  max_lag_s: 0.25               # a slower machine: behind the wall clock by this much, stop catching up
  push_force_N: 3.0             # J/L (horizontal) and I/K (vertical) push while held
  speed_step_mps: 0.05          # Up/Down change of the desired speed
  slow_motion_factor: 0.25      # S toggles this fraction of real time
  step_s: 0.01                  # Right arrow (paused) advances this much simulated time
  scroll_zoom: 0.05             # camera zoom per scroll step (MuJoCo's mjMOUSE_ZOOM units)
