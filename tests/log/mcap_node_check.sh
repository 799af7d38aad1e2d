#!/bin/sh
# Runs `stride sim` and checks its log.mcap with the independent Node reader (mcap_check.mjs).
#   mcap_node_check.sh full <stride> <scenario>   finished 3 s run, indexed read vs cycles.csv
#   mcap_node_check.sh kill <stride> <scenario>   kill -9 mid-run after the first flushes,
#                                                 streaming read of the cut file
# Exit 77 (skipped) only when node is not installed.
set -u
mode=$1 stride=$2 scenario=$3
here=$(cd "$(dirname "$0")" && pwd)
command -v node >/dev/null 2>&1 || { echo "node not installed: skipped"; exit 77; }
dir=$(mktemp -d /tmp/stride-mcap-check.XXXXXX)
trap 'rm -rf "$dir"' EXIT

if [ "$mode" = full ]; then
  "$stride" sim "$scenario" --duration 3 --out "$dir/run" >/dev/null || exit 1
  node "$here/mcap_check.mjs" full "$dir/run"
  exit $?
fi

# Long enough that it is still running when killed; small chunks so several are flushed early.
"$stride" sim "$scenario" --duration 120 --set log.mcap.chunk_bytes=65536 --out "$dir/run" \
  >/dev/null 2>&1 &
pid=$!
# Wait until at least ~4 chunks (256 KB) are on disk, at most 60 s.
i=0
while :; do
  size=$(stat -c %s "$dir/run/log.mcap" 2>/dev/null || echo 0)
  [ "$size" -gt 262144 ] && break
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
node "$here/mcap_check.mjs" truncated "$dir/run" || exit 1
# The kill usually lands between two chunks; cut 3000 bytes more to end inside one as well.
mkdir -p "$dir/cut"
cp "$dir/run/cycles.csv" "$dir/cut/"
size=$(stat -c %s "$dir/run/log.mcap")
head -c $((size - 3000)) "$dir/run/log.mcap" >"$dir/cut/log.mcap"
node "$here/mcap_check.mjs" truncated "$dir/cut" || exit 1
# stride's own reader reads the same file up to its last complete chunk.
"$stride" log info "$dir/run/log.mcap" || exit 1
