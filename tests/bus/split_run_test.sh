#!/bin/sh
# (b) The split run (sim node + controller node under stride launch) walks and matches the
# in-process `stride sim` of the same scenario: summary metrics within 1e-9 (relative), and in
# fact cycles.csv and log.mcap are byte-identical (both loops are lockstep on the same doubles).
# usage: split_run_test.sh <stride> <duration_s>   (inside isolated.sh)
set -eu
STRIDE=$1
DURATION=$2
WORK=$(mktemp -d /tmp/stride-bus-split-XXXXXX)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
cat > split.yaml <<YAML
launch:
  name: split_test
  stop_timeout_s: 5
  nodes:
    - name: sim
      args: [node, sim, rigid_walk, --duration, "$DURATION", --out, split]
    - name: controller
      args: [node, controller, rigid_walk, --duration, "$DURATION"]
YAML
"$STRIDE" launch split.yaml
"$STRIDE" sim rigid_walk --duration "$DURATION" --out inproc > /dev/null
python3 - split/summary.json inproc/summary.json <<'PY'
import json, sys
split, inproc = (json.load(open(p)) for p in sys.argv[1:3])
if split["outcome"] != "walked" or split["fell"] or split["steps"] < 10:
    sys.exit(f"split run did not walk: {split['outcome']} ({split['outcome_reason']}), "
             f"steps={split['steps']}")
def flat(d, prefix=""):
    for k, v in d.items():
        if isinstance(v, dict):
            yield from flat(v, prefix + k + ".")
        else:
            yield prefix + k, v
a, b = dict(flat(split)), dict(flat(inproc))
bad = []
for k in sorted(set(a) | set(b)):
    if k in ("wall_time_s", "real_time_factor"):
        continue
    x, y = a.get(k), b.get(k)
    if isinstance(x, (int, float)) and isinstance(y, (int, float)) and not isinstance(x, bool):
        if abs(x - y) > 1e-9 * max(1.0, abs(y)):
            bad.append(f"{k}: split {x} vs in-process {y}")
    elif x != y:
        bad.append(f"{k}: split {x!r} vs in-process {y!r}")
if bad:
    sys.exit("summary differs:\n  " + "\n  ".join(bad))
print(f"split == in-process: {split['steps']} steps, v = {split['mean_velocity_mps']:.4f} m/s, "
      f"split RTF {split['real_time_factor']:.1f}x vs {inproc['real_time_factor']:.1f}x")
PY
cmp split/cycles.csv inproc/cycles.csv
echo "cycles.csv byte-identical ($(wc -l < split/cycles.csv) lines)"
cmp split/log.mcap inproc/log.mcap
echo "log.mcap byte-identical ($(wc -c < split/log.mcap) bytes)"
