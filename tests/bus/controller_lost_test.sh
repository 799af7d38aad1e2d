#!/bin/sh
# The sim node, when its controller disappears mid-run (kill -9), puts the motors into damping
# after bus.command_timeout_s, says so, still writes its run folder and exits 3; the run's
# outcome is a fault (the link died), never "walked".
# usage: controller_lost_test.sh <stride>   (inside isolated.sh)
set -eu
STRIDE=$1
WORK=$(mktemp -d /tmp/stride-bus-lost-XXXXXX)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
"$STRIDE" node sim rigid_walk --duration 600 --real-time --out run --set bus.command_timeout_s=0.5 \
  > sim.log 2>&1 &
SIM=$!
"$STRIDE" node controller rigid_walk --duration 600 > controller.log 2>&1 &
CTL=$!
i=0
until [ -f run/cycles.csv ] && [ "$(wc -l < run/cycles.csv)" -gt 200 ]; do
  i=$((i + 1))
  if [ $i -gt 300 ]; then echo "the run did not start within 30 s"; cat sim.log; exit 1; fi
  sleep 0.1
done
kill -9 $CTL
set +e
wait $SIM
CODE=$?
set -e
cat sim.log
[ $CODE -eq 3 ] || { echo "sim node exited $CODE, expected 3 (link lost)"; exit 1; }
grep -q "within 0.50 s (bus.command_timeout_s): motors to damping" sim.log
grep -q "(node sim): FAULT after [0-9.]* s (link lost: no joint command" sim.log
[ -f run/summary.json ] || { echo "no summary.json"; exit 1; }
python3 - run/summary.json <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
if s["outcome"] != "fault" or s["fell"]:
    sys.exit(f"outcome {s['outcome']!r}, fell {s['fell']}: expected a fault")
if not s["outcome_reason"].startswith("link lost: no joint command"):
    sys.exit(f"outcome_reason {s['outcome_reason']!r}")
print(f"summary.json: fault: {s['outcome_reason']}")
PY
echo "controller loss handled"
