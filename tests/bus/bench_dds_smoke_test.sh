#!/bin/sh
# `stride bench dds` runs end to end and reports sane figures (a smoke test: no speed target).
# usage: bench_dds_smoke_test.sh <stride>   (inside isolated.sh)
set -eu
"$1" bench dds --seconds 0.5 --json > bench.json
cat bench.json
python3 - bench.json <<'PY'
import json, sys
b = json.load(open(sys.argv[1]))
hop, rt = b["latency_us"], b["lockstep_round_trip_us"]
assert b["transport"] == "loopback_shm", b
assert 0 < b["received"] <= b["sent"], b  # a loaded machine drops some: no target here
assert 0 < hop["p50"] <= hop["p99"] <= hop["max"], hop
assert rt["answered"] > 0 and 0 < rt["p50"] <= rt["p99"] <= rt["max"], rt
print("bench dds ok")
PY
rm -f bench.json
