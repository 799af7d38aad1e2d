#!/bin/sh
# `stride view` on a virtual X display: start it under xvfb-run, take a screenshot of the whole
# screen from outside the program (xwd -root), check that it shows the robot, then end it with
# SIGTERM (must exit 0 promptly); a second start must end by itself with --exit-after.
# usage: view_xvfb_test.sh STRIDE_EXE [SCREENSHOT.ppm]
# Exit 77 (ctest: skipped) without xvfb-run, xauth, xwd or xwdtopnm.
set -eu
stride=$1
keep=${2:-}
for tool in xvfb-run xauth xwd xwdtopnm timeout; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "SKIP: $tool not found (Debian packages xvfb xauth x11-apps netpbm)"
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
"$stride" view rigid_walk --exit-after 60 --set viewer.width_px=640 --set viewer.height_px=480 \
  --set viewer.font_scale_percent=100 \
  >"$work/view.out" 2>"$work/view.err" &
pid=$!
sleep 4
xwd -root -silent > "$work/screen.xwd"
start=$(date +%s)
kill -TERM $pid
wait $pid
echo $? > "$work/term.rc"
echo $(( $(date +%s) - start )) > "$work/term.seconds"
# Second start: ends on its own.
timeout 60 "$stride" view rigid_walk --exit-after 2 --set viewer.width_px=320 \
  --set viewer.height_px=240 >>"$work/view.out" 2>>"$work/view.err"
echo $? > "$work/exit_after.rc"
SESSION
xvfb-run -a -s "-screen 0 800x600x24" sh "$work/session.sh" "$stride" "$work" ||
  fail "xvfb-run failed"

[ "$(cat "$work/term.rc")" = 0 ] || fail "stride view exited $(cat "$work/term.rc") on SIGTERM"
[ "$(cat "$work/term.seconds")" -le 5 ] || fail "stride view took $(cat "$work/term.seconds") s to stop"
[ "$(cat "$work/exit_after.rc")" = 0 ] || fail "stride view --exit-after exited $(cat "$work/exit_after.rc")"
[ ! -s "$work/view.err" ] || fail "stride view wrote to stderr"

xwdtopnm "$work/screen.xwd" > "$work/screen.ppm" 2>/dev/null || fail "xwdtopnm"
[ -z "$keep" ] || cp "$work/screen.ppm" "$keep"
# The screenshot: not uniform, not black, and the robot's colours (orange feet, blue links) in
# the window's area.
/usr/bin/python3 - "$work/screen.ppm" <<'PY' || fail "the screenshot does not show the robot"
import sys
data = open(sys.argv[1], "rb").read()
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
colours, lit, orange, blue = set(), 0, 0, 0
for i in range(0, len(px), 3):
    r, g, b = px[i], px[i + 1], px[i + 2]
    colours.add((r >> 3, g >> 3, b >> 3))
    lit += r + g + b > 60
    orange += r > 150 and 50 < g < 170 and b < 90 and r > g + 50
    blue += b > 120 and b > r + 70
print(f"screenshot {w}x{h}: {len(colours)} colours, {lit} lit, {orange} orange, {blue} blue pixels")
ok = len(colours) > 50 and lit > 0.2 * w * h and orange > 30 and blue > 60
sys.exit(0 if ok else 1)
PY
echo "PASS"
