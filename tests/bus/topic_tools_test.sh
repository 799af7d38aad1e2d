#!/bin/sh
# stride topic list|echo|hz against a running sim + controller pair (paced at real time).
# usage: topic_tools_test.sh <stride>   (inside isolated.sh)
set -eu
STRIDE=$1
WORK=$(mktemp -d /tmp/stride-bus-topic-XXXXXX)
cd "$WORK"
"$STRIDE" node sim rigid_walk --duration 600 --real-time --no-log > sim.log 2>&1 &
SIM=$!
"$STRIDE" node controller rigid_walk --duration 600 > controller.log 2>&1 &
CTL=$!
cleanup() { kill -INT $SIM $CTL 2>/dev/null || true; wait $SIM $CTL 2>/dev/null || true; rm -rf "$WORK"; }
trap cleanup EXIT
"$STRIDE" topic echo /joint_states --count 1 > echo.txt
cat echo.txt
grep -q '^- right_hip$' echo.txt
grep -q '^- left_knee$' echo.txt
grep -q '^position: \[' echo.txt
"$STRIDE" topic list --seconds 3 > list.txt
cat list.txt
for t in "/joint_states .*sensor_msgs/msg/JointState" "/imu/pelvis .*sensor_msgs/msg/Imu" \
         "/stride/observation .*stride_msgs/msg/Observation .*reliable" \
         "/stride/joint_command .*stride_msgs/msg/JointCommand" \
         "/stride/walking_state .*stride_msgs/msg/WalkingState" \
         "/stride/push_force .*geometry_msgs/msg/WrenchStamped .*best effort"; do
  grep -q "^$t" list.txt || { echo "missing in topic list: $t"; exit 1; }
done
"$STRIDE" topic hz /stride/observation --seconds 2.5 > hz.txt
cat hz.txt
# --real-time paces the lockstep at (at most) the 1 kHz control rate; on a loaded machine it can
# be slower, so only the upper bound and a working measurement are checked (no speed target).
python3 - hz.txt <<'PY'
import re, sys
rates = [float(m) for m in re.findall(r"average rate: ([0-9.]+) Hz", open(sys.argv[1]).read())]
if not rates or not 20 <= rates[-1] <= 1300:
    sys.exit(f"expected a rate in [20, 1300] Hz, got {rates}")
PY
echo "topic tools ok"
