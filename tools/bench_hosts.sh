#!/usr/bin/env bash
# Benchmark of a set spread over three hosts (network namespaces, deploy/netns_hosts.sh) against
# the same set on one host, plain and secure, in one run. Prints a table of the lock-step loop's
# steps per second (Clock 0 to the final Clock) and whether each recording equals the in-process
# run's. Hosts: world+planner+logger / sensors / agents. Plain sets across hosts use a Discovery
# Server, secure ones initial peers (docs/hosts.md). Needs root. Noisy on a shared machine.
#   usage: tools/bench_hosts.sh [SCENARIO] [MISSION_TIME] [DOMAIN]
set -euo pipefail
cd "$(dirname "$0")/.."
SCENARIO=${1:-sim/scenarios/visitation-team.json}
T=${2:-30}
DOMAIN=${3:-153}
VIGIL=${VIGIL:-$PWD/build/tools/vigil}
PROFILE=$PWD/deploy/profiles/vigil-hosts.xml
OUT=$(mktemp -d /tmp/vigil-hosts.XXXXXX)
P=vb$$
NS=deploy/netns_hosts.sh
trap 'bash $NS down $P 3 >/dev/null 2>&1; rm -rf "$OUT"' EXIT
bash $NS up $P 3
field() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@" 2>/dev/null || echo 0; }
"$VIGIL" run "$SCENARIO" --in-process --quiet --mission-time "$T" --out "$OUT/inproc" >/dev/null
"$VIGIL" security init "$OUT/sec" --scenario "$SCENARIO" >/dev/null
bash $NS run $P 1 "$OUT/shm1" fast-discovery-server -i 0 -l 10.231.0.1 -p 11811 >/dev/null 2>&1 &
DS=$!
PEERS=10.231.0.1,10.231.0.2,10.231.0.3
one_host() {  # NAME SECURITY...
  local name=$1; shift
  bash $NS run $P 1 "$OUT/shm1" "$VIGIL" launch "$SCENARIO" --domain "$DOMAIN" --mission-time "$T" \
    --profile "$PROFILE" "$@" --out "$OUT/$name" --json "$OUT/$name.json" >/dev/null 2>"$OUT/$name.err" ||
    echo "$name failed: $(tail -n 2 "$OUT/$name.err")" >&2
}
three_hosts() {  # NAME OPTIONS...
  local name=$1; shift
  local h=1 pids=()
  for only in world,planner,logger sensor agent; do
    bash $NS run $P $h "$OUT/shm$h" "$VIGIL" launch "$SCENARIO" --domain "$DOMAIN" --only $only \
      --mission-time "$T" --discovery-timeout 120 --profile "$PROFILE" "$@" --out "$OUT/$name-h$h" \
      --json "$OUT/$name-h$h.json" >/dev/null 2>&1 &
    pids+=($!)
    h=$((h + 1))
  done
  wait "${pids[@]}" || true
}
one_host plain-1 --insecure --discovery-server 10.231.0.1:11811
three_hosts plain-3 --insecure --discovery-server 10.231.0.1:11811
one_host secure-1 --secure "$OUT/sec" --peers 10.231.0.1
three_hosts secure-3 --secure "$OUT/sec" --peers $PEERS
kill $DS 2>/dev/null || true
printf "%-10s %14s %14s %8s %s\n" set "one host" "three hosts" ratio "equal recordings (1 / 3)"
for s in plain secure; do
  a=$(field "$OUT/$s-1.json" "d['stepping_steps_per_second']")
  b=$(field "$OUT/$s-3-h1.json" "d['stepping_steps_per_second']")
  e1=$("$VIGIL" record diff "$OUT/inproc/run.vrec" "$OUT/$s-1/run.vrec" >/dev/null && echo yes || echo no)
  e3=$("$VIGIL" record diff "$OUT/inproc/run.vrec" "$OUT/$s-3-h1/run.vrec" >/dev/null && echo yes || echo no)
  printf "%-10s %12.1f/s %12.1f/s %7.1fx %s / %s\n" $s "$a" "$b" "$(python3 -c "print($a/$b if $b else 0)")" "$e1" "$e3"
done
echo "(lock-step steps/s of the world's host; load: $(cut -d' ' -f1-3 /proc/loadavg))"
