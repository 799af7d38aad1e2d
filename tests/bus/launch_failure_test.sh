#!/bin/sh
# stride launch: a node that fails stops the others and launch exits with its code; a bad launch
# file is a clear error (exit 2) naming file and key.
# usage: launch_failure_test.sh <stride>   (inside isolated.sh)
set -eu
STRIDE=$1
WORK=$(mktemp -d /tmp/stride-bus-launchfail-XXXXXX)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
cat > fail.yaml <<YAML
launch:
  name: one_fails
  stop_timeout_s: 5
  nodes:
    - name: sim
      args: [node, sim, rigid_walk, --duration, "600", --no-log]
    - name: controller
      args: [node, controller, no_such_scenario]
YAML
set +e
"$STRIDE" launch fail.yaml > fail.log 2>&1
CODE=$?
set -e
cat fail.log
[ $CODE -eq 2 ] || { echo "launch exited $CODE, expected the controller's 2"; exit 1; }
grep -q "no_such_scenario: no such scenario" fail.log
grep -q "controller failed: stopping all nodes" fail.log
grep -Eq "sim: exited with (0|130 \(stopped before it was up\))" fail.log
cat > bad.yaml <<YAML
launch:
  name: bad
  stop_timeout_s: 5
  nodes:
    - name: sim
      argz: [node, sim, rigid_walk]
YAML
set +e
"$STRIDE" launch bad.yaml > bad.log 2>&1
CODE=$?
set -e
cat bad.log
[ $CODE -eq 2 ] || { echo "bad launch file: exit $CODE, expected 2"; exit 1; }
grep -q "bad.yaml" bad.log
grep -q "launch.nodes.0.args" bad.log
# The optional per-node keys are type-checked too (the hardware launch files use both).
set +e
"$STRIDE" launch "$(dirname "$STRIDE")/../../config/launch/hardware_dry_run.yaml" \
  --set launch.nodes.0.required=maybe > req.log 2>&1
CODE=$?
set -e
cat req.log
[ $CODE -eq 2 ] || { echo "required=maybe: exit $CODE, expected 2"; exit 1; }
grep -q "launch.nodes.0.required" req.log
echo "launch failure handling ok"
