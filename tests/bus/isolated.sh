#!/bin/sh
# Runs a command the way every DDS test here runs: in its own network namespace (only `lo`, up)
# and with a private /dev/shm, so no packet leaves the machine and parallel tests cannot discover
# each other over UDP or shared memory. As root (CI) plain namespaces; otherwise a user namespace.
if [ "$(id -u)" -eq 0 ]; then
  set -- unshare --net --mount sh -c \
    'mount -t tmpfs -o size=256m stride-test-shm /dev/shm && ip link set lo up && exec "$@"' \
    isolated "$@"
else
  set -- unshare --user --map-root-user --net --mount sh -c \
    'mount -t tmpfs -o size=256m stride-test-shm /dev/shm && ip link set lo up && exec "$@"' \
    isolated "$@"
fi
exec "$@"
