#!/bin/sh
# Runs a command in a fresh network namespace whose only interface is lo, up and multicast-capable, so DDS
# discovery (SPDP multicast) works and no RTPS traffic leaves the machine. Needs root (or CAP_SYS_ADMIN).
# Usage: tests/ros2/netns.sh COMMAND [ARG...]
set -eu

if [ "$#" -eq 0 ]; then
    echo "usage: $0 COMMAND [ARG...]" >&2
    exit 2
fi
for tool in unshare ip; do
    if ! command -v "$tool" >/dev/null 2>&1; then
        echo "$0: '$tool' not found (util-linux unshare and iproute2 ip are needed for the network namespace)" >&2
        exit 127
    fi
done

# Inside the namespace: lo starts down and without multicast; the 224.0.0.0/4 route sends the SPDP/SEDP
# multicast to it (there is no other route).
exec unshare --net -- sh -eu -c '
    ip link set lo up
    ip link set lo multicast on
    ip route add 224.0.0.0/4 dev lo
    exec "$@"
' netns "$@"
