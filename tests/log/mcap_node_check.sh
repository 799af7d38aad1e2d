#!/bin/sh
# Runs `stride sim` and checks its log.mcap with the independent Node reader (mcap_check.mjs).
#   mcap_node_check.sh full <stride> <scenario>   finished 3 s run (zstd chunks, the default),
#                                                 indexed read vs cycles.csv; then a 1 s run with
#                                                 log.mcap.compression=none and a propeller push,
#                                                 the same check plus non-zero requests
#   mcap_node_check.sh kill <stride> <scenario>   kill -9 mid-run after the first flushes,
#                                                 streaming read of the cut (zstd) file
# Exit 77 (skipped) only when node is not installed.
set -u
mode=$1 stride=$2 scenario=$3
here=$(cd "$(dirname "$0")" && pwd)
command -v node >/dev/null 2>&1 || { echo "node not installed: skipped"; exit 77; }
dir=$(mktemp -d /tmp/stride-mcap-check.XXXXXX)
trap 'rm -rf "$dir"' EXIT

if [ "$mode" = full ]; then
  "$stride" sim "$scenario" --duration 3 --out "$dir/run" >/dev/null || exit 1
  node "$here/mcap_check.mjs" full "$dir/run" zstd || exit 1
  # With a propeller push from 0.4 s (the scenario plus a disturbance), so that
  # /stride/propeller_command carries non-zero requests to compare with cycles.csv.
  printf 'include: %s\nsim:\n  disturbances:\n    - {propeller: horizontal, type: step, start_s: 0.4, magnitude_N: 2.0}\n' \
    "$scenario" >"$dir/pushed.yaml"
  "$stride" sim "$dir/pushed.yaml" --duration 1 --set log.mcap.compression=none \
    --out "$dir/plain" >/dev/null || exit 1
  node "$here/mcap_check.mjs" full "$dir/plain" none push
  exit $?
fi

# Long enough that it is still running when killed; small chunks so several are flushed early.
"$stride" sim "$scenario" --duration 120 --set log.mcap.chunk_bytes=65536 --out "$dir/run" \
  >/dev/null 2>&1 &
pid=$!
# Wait until at least ~4 chunks (zstd: ~16 KB each on disk) are written, at most 60 s.
i=0
while :; do
  size=$(stat -c %s "$dir/run/log.mcap" 2>/dev/null || echo 0)
  [ "$size" -gt 65536 ] && break
  i=$((i + 1))
  if [ $i -gt 600 ] || ! kill -0 $pid 2>/dev/null; then
    echo "stride sim did not write log.mcap in time (size $size)"
    kill -9 $pid 2>/dev/null
    exit 1
  fi
  sleep 0.1
done
kill -9 $pid
wait $pid 2>/dev/null
cycles() { sed -n 's/^truncated: \([0-9]*\) cycles.*/\1/p' "$1"; }
node "$here/mcap_check.mjs" truncated "$dir/run" zstd >"$dir/run.out" || { cat "$dir/run.out"; exit 1; }
cat "$dir/run.out"
# The kill usually lands between two chunks; cut 12000 bytes more (more than one chunk's message
# indexes, less than a compressed 64 KB chunk) so the file also ends inside a compressed chunk.
mkdir -p "$dir/cut"
cp "$dir/run/cycles.csv" "$dir/cut/"
size=$(stat -c %s "$dir/run/log.mcap")
head -c $((size - 12000)) "$dir/run/log.mcap" >"$dir/cut/log.mcap"
node "$here/mcap_check.mjs" truncated "$dir/cut" zstd >"$dir/cut.out" || { cat "$dir/cut.out"; exit 1; }
cat "$dir/cut.out"
if [ "$(cycles "$dir/cut.out")" -ge "$(cycles "$dir/run.out")" ]; then
  echo "FAIL: the cut did not end inside a chunk (as many cycles as the uncut file)"
  exit 1
fi
# stride's own reader reads the same file up to its last complete chunk.
"$stride" log info "$dir/run/log.mcap" || exit 1
"$stride" log info "$dir/cut/log.mcap" || exit 1
