#!/usr/bin/env bash
# Several "hosts" on this machine, as Linux network namespaces: to rehearse a set spread over
# several hosts (docs/hosts.md) and to test it (tests/dds/hosts_test.cc). Needs root
# (CAP_NET_ADMIN and CAP_SYS_ADMIN). Nothing leaves the machine: the hosts hang on a bridge that
# lives in a namespace of its own, and their addresses (10.231.0.I/24) exist only inside them.
#   deploy/netns_hosts.sh up PREFIX N          create hosts PREFIXh1..PREFIXhN
#   deploy/netns_hosts.sh down PREFIX N        kill what runs in them and remove them
#   deploy/netns_hosts.sh run PREFIX I SHM CMD...
#       run CMD on host I, with directory SHM as its /dev/shm (one per host: shared memory
#       connects the processes of one host only, as on real hosts)
set -euo pipefail
usage() { sed -n 2,12p "$0" >&2; exit 2; }
[ $# -ge 3 ] || usage
cmd=$1 p=$2
case "$cmd" in
  up)
    n=$3
    ip netns add "${p}sw"
    ip -n "${p}sw" link add br0 type bridge
    ip -n "${p}sw" link set br0 up
    for i in $(seq 1 "$n"); do
      ip netns add "${p}h$i"
      ip link add "${p}e$i" netns "${p}h$i" type veth peer name "${p}s$i" netns "${p}sw"
      ip -n "${p}sw" link set "${p}s$i" master br0 up
      ip -n "${p}h$i" addr add "10.231.0.$i/24" dev "${p}e$i"
      ip -n "${p}h$i" link set "${p}e$i" up
      ip -n "${p}h$i" link set lo up
    done
    ;;
  down)
    n=$3
    for i in $(seq 1 "$n") sw; do
      ns="${p}h$i"
      [ "$i" = sw ] && ns="${p}sw"
      for pid in $(ip netns pids "$ns" 2>/dev/null); do kill -9 "$pid" 2>/dev/null || true; done
      ip netns del "$ns" 2>/dev/null || true
    done
    ;;
  run)
    [ $# -ge 5 ] || usage
    i=$3 shm=$4
    shift 4
    mkdir -p "$shm"
    exec ip netns exec "${p}h$i" unshare --mount -- \
      sh -c 'mount --bind "$0" /dev/shm && exec "$@"' "$shm" "$@"
    ;;
  *) usage ;;
esac
