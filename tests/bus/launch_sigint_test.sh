#!/bin/sh
# (c) stride launch stops every node cleanly on SIGINT: both nodes exit 0, launch exits 0 within
# its stop timeout, the sim node still writes its run folder, and no node process is left.
# usage: launch_sigint_test.sh <stride>   (inside isolated.sh)
set -eu
STRIDE=$1
WORK=$(mktemp -d /tmp/stride-bus-launch-XXXXXX)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
cat > long.yaml <<YAML
launch:
  name: long_run
  stop_timeout_s: 5
  nodes:
    - name: sim
      args: [node, sim, rigid_walk, --duration, "600", --real-time, --out, run]
    - name: controller
      args: [node, controller, rigid_walk, --duration, "600"]
YAML
"$STRIDE" launch long.yaml > launch.log 2>&1 &
LAUNCH=$!
# Wait (bounded) until the run is under way: the sim node has logged control cycles.
i=0
until [ -f run/cycles.csv ] && [ "$(wc -l < run/cycles.csv)" -gt 200 ]; do
  i=$((i + 1))
  if [ $i -gt 300 ]; then echo "the run did not start within 30 s"; cat launch.log; exit 1; fi
  sleep 0.1
done
kill -INT $LAUNCH
i=0
while kill -0 $LAUNCH 2>/dev/null; do
  i=$((i + 1))
  if [ $i -gt 100 ]; then echo "launch still running 10 s after SIGINT"; cat launch.log; exit 1; fi
  sleep 0.1
done
set +e
wait $LAUNCH
CODE=$?
set -e
cat launch.log
[ $CODE -eq 0 ] || { echo "launch exited $CODE"; exit 1; }
grep -q "sim: exited with 0" launch.log
grep -q "controller: exited with 0" launch.log
grep -q "killing" launch.log && { echo "a node had to be killed"; exit 1; }
[ -f run/summary.json ] || { echo "no summary.json after the stop"; exit 1; }
for pid in $(sed -n 's/.*started (pid \([0-9]*\)).*/\1/p' launch.log); do
  if kill -0 "$pid" 2>/dev/null; then echo "node pid $pid survived"; exit 1; fi
done
echo "launch stopped cleanly"
