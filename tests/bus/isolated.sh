#!/bin/sh
# Runs a command the way every DDS test here runs: in its own network namespace (only `lo`, up)
# and with a private /dev/shm, so no packet leaves the machine and parallel tests cannot discover
# each other over UDP or shared memory.
exec unshare --net --mount sh -c \
  'mount -t tmpfs -o size=256m stride-test-shm /dev/shm && ip link set lo up && exec "$@"' \
  isolated "$@"
