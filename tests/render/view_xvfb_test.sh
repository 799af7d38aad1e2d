#!/bin/sh
# `stride view` on a virtual X display: start it under xvfb-run, take a screenshot of the whole
# screen from outside the program (xwd -root), check that it shows the robot; press keys with
# xdotool (Space pauses: the screen stops changing; Right steps: it changes once; R resets);
# end it with SIGTERM (must exit 0 promptly); a second start must end by itself (--exit-after).
# usage: view_xvfb_test.sh STRIDE_EXE [SCREENSHOT.ppm]
# Exit 77 (ctest: skipped) without xvfb-run, xauth, xwd, xwdtopnm or xdotool.
set -eu
stride=$1
keep=${2:-}
for tool in xvfb-run xauth xwd xwdtopnm xdotool timeout; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "SKIP: $tool not found (Debian packages xvfb xauth x11-apps netpbm xdotool)"
    exit 77
  fi
done
work=$(mktemp -d /tmp/stride-view-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() {
  echo "FAIL: $*"
  [ -f "$work/view.err" ] && cat "$work/view.err"
  exit 1
}

# Inside the virtual display: the viewer in the background, a screenshot after it has drawn for
# a while, then SIGTERM. The viewer's exit code and how long it took to stop go to files.
cat > "$work/session.sh" <<'SESSION'
set -u
stride=$1
work=$2
shot() { xwd -root -silent > "$work/$1.xwd"; }
same() { cmp -s "$work/$1.xwd" "$work/$2.xwd"; }
# Shoot NAME until it differs from REF (every 0.25 s, up to TRIES); 1 if it never did.
wait_change() {
  n=0
  shot "$2"
  while same "$1" "$2"; do
    n=$((n + 1))
    [ $n -le "$3" ] || return 1
    sleep 0.25
    shot "$2"
  done
}
# Shoot NAME until two shots 0.5 s apart are equal (up to 20 tries); 1 if it never settled.
wait_still() {
  n=0
  shot "$1"
  sleep 0.5
  shot "$1.next"
  while ! same "$1" "$1.next"; do
    n=$((n + 1))
    [ $n -le 20 ] || return 1
    mv "$work/$1.next.xwd" "$work/$1.xwd"
    sleep 0.5
    shot "$1.next"
  done
}
check() { if "$@"; then r=ok; else r=FAILED; fi; echo "$* $r at $(date +%s.%N | cut -c7-14)" >> "$work/checks"; }

shot blank
"$stride" view rigid_walk --exit-after 90 --set viewer.width_px=640 --set viewer.height_px=480 \
  --set viewer.font_scale_percent=100 --set viewer.speed_step_mps=0.05 \
  >"$work/view.out" 2>"$work/view.err" &
pid=$!
# The window, then its frames changing (loading and the first draw can take long on a loaded
# machine), then 2 s of the run: the robot is standing or walking.
check wait_change blank first 240
check wait_change first drawing 240
sleep 2
shot screen
check wait_change screen running 20         # running: the picture changes
window=$(xdotool search --name "stride view" | head -n 1)
xdotool windowfocus --sync "$window" 2>/dev/null || true
xdotool key space
check wait_still paused                     # Space: it stops changing
xdotool key Right
check wait_change paused stepped 20         # Right: it moves once ...
check wait_still stepped                    # ... and stays paused
xdotool keydown l
check wait_change stepped pushed 20         # L held: the push arrow appears (checked below)
check wait_still pushed
xdotool keyup l
check wait_still released
xdotool key r
check wait_change released reset 40         # R: back to the start (still paused)
xdotool key Up Up Up Down
sleep 1
start=$(date +%s)
kill -TERM $pid
wait $pid
echo $? > "$work/term.rc"
echo $(( $(date +%s) - start )) > "$work/term.seconds"
# Second start: ends on its own.
timeout 90 "$stride" view rigid_walk --exit-after 2 --set viewer.width_px=320 \
  --set viewer.height_px=240 >>"$work/view.out" 2>>"$work/view.err"
echo $? > "$work/exit_after.rc"
SESSION
xvfb-run -a -s "-screen 0 640x480x24" sh "$work/session.sh" "$stride" "$work" ||
  fail "xvfb-run failed"

[ "$(cat "$work/term.rc")" = 0 ] || fail "stride view exited $(cat "$work/term.rc") on SIGTERM"
[ "$(cat "$work/term.seconds")" -le 5 ] || fail "stride view took $(cat "$work/term.seconds") s to stop"
[ "$(cat "$work/exit_after.rc")" = 0 ] || fail "stride view --exit-after exited $(cat "$work/exit_after.rc")"
[ ! -s "$work/view.err" ] || fail "stride view wrote to stderr"
cat "$work/checks"
if grep -q " FAILED " "$work/checks"; then fail "the viewer did not react as expected (above)"; fi
# R while paused: back to t = 0, still paused, until SIGTERM; then Up Up Up Down: +0.1 m/s on
# rigid_walk's 0.2 m/s (viewer.speed_step_mps = 0.05).
grep -q "quit at t = 0.000 s simulated (1 resets), v desired 0.300 m/s" "$work/view.out" ||
  fail "R or Up/Down did not work: $(head -n 1 "$work/view.out")"

xwdtopnm "$work/screen.xwd" > "$work/screen.ppm" 2>/dev/null || fail "xwdtopnm"
xwdtopnm "$work/pushed.xwd" > "$work/pushed.ppm" 2>/dev/null || fail "xwdtopnm"
[ -z "$keep" ] || { cp "$work/screen.ppm" "$keep"; cp "$work/pushed.ppm" "$keep.pushed.ppm"; }
# The screenshot: not uniform, not black, and the robot's colours (orange feet, blue links); with
# L held (push +x), the force arrow's magenta, which the first screenshot has none of.
/usr/bin/python3 - "$work/screen.ppm" "$work/pushed.ppm" <<'PY' || fail "the screenshots do not show the robot / the push"
import sys


def load(path):
  data = open(path, "rb").read()
# binary PPM: P6 <w> <h> <maxval> then RGB samples
  fields, pos = [], 0
  while len(fields) < 4:
    while data[pos:pos + 1].isspace():
      pos += 1
    if data[pos:pos + 1] == b"#":
      pos = data.index(b"\n", pos) + 1
      continue
    end = pos
    while not data[end:end + 1].isspace():
      end += 1
    fields.append(data[pos:end])
    pos = end
  pos += 1
  assert fields[0] == b"P6", fields
  w, h, maxval = int(fields[1]), int(fields[2]), int(fields[3])
  size = 1 if maxval < 256 else 2  # xwdtopnm writes 16-bit samples (big-endian)
  raw = data[pos:pos + 3 * w * h * size]
  px = raw if size == 1 else raw[0::2]  # the high bytes
  assert len(px) == 3 * w * h, (len(px), w, h)
  return w, h, px


def counts(px):
  colours, lit, orange, blue, magenta = set(), 0, 0, 0, 0
  for i in range(0, len(px), 3):
    r, g, b = px[i], px[i + 1], px[i + 2]
    colours.add((r >> 3, g >> 3, b >> 3))
    lit += r + g + b > 60
    orange += r > 150 and 50 < g < 170 and b < 90 and r > g + 50
    blue += b > 120 and b > r + 70
    magenta += r > 180 and g < 110 and b > 90 and r > b + 40
  return len(colours), lit, orange, blue, magenta


w, h, px = load(sys.argv[1])
colours, lit, orange, blue, magenta = counts(px)
print(f"screenshot {w}x{h}: {colours} colours, {lit} lit, {orange} orange, {blue} blue, "
      f"{magenta} magenta pixels")
_, _, pushed = load(sys.argv[2])
pushed_magenta = counts(pushed)[4]
print(f"with L held: {pushed_magenta} magenta (arrow) pixels")
ok = (colours > 50 and lit > 0.2 * w * h and orange > 30 and blue > 60 and magenta == 0 and
      pushed_magenta > 30)
sys.exit(0 if ok else 1)
PY
echo "PASS"
