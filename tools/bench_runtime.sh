#!/usr/bin/env bash
# Benchmark of the runtime: steps per second over DDS (vigil launch, lock-step) against in-process
# (vigil run) for the same scenario, and the planner-to-agent command latency (median, p99) in
# free-running mode. Prints a table. The DDS rate is that of the lock-step loop (Clock 0 to the
# final Clock in the recording), without process start-up and teardown. Noisy on a shared machine.
#   usage: tools/bench_runtime.sh [SCENARIO] [MISSION_TIME] [RATE_HZ] [DOMAIN]
set -euo pipefail
cd "$(dirname "$0")/.."
SCENARIO=${1:-sim/scenarios/visitation-team.json}
T=${2:-100}
RATE=${3:-200}
DOMAIN=${4:-140}
VIGIL=${VIGIL:-build/tools/vigil}
OUT=$(mktemp -d /tmp/vigil-bench.XXXXXX)
trap 'rm -rf "$OUT"' EXIT
field() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }
for v in central decentralized; do
  "$VIGIL" run "$SCENARIO" --in-process --quiet --variant $v --mission-time "$T" --out "$OUT/run-$v" --json "$OUT/run-$v.json" >/dev/null
  "$VIGIL" launch "$SCENARIO" --variant $v --mission-time "$T" --domain "$DOMAIN" --out "$OUT/launch-$v" --json "$OUT/launch-$v.json" >/dev/null 2>&1
done
"$VIGIL" launch "$SCENARIO" --variant central --mission-time "$T" --rate "$RATE" --domain "$DOMAIN" --out "$OUT/free" >/dev/null 2>&1
"$VIGIL" report "$OUT/free/run.vrec" --out "$OUT/free-report" --json "$OUT/free.json" >/dev/null
printf "%-14s %12s %12s %8s %10s\n" variant "in-process" "DDS" ratio "equal rec"
for v in central decentralized; do
  a=$(field "$OUT/run-$v.json" "d['steps_per_second']"); b=$(field "$OUT/launch-$v.json" "d['stepping_steps_per_second']")
  eq=$("$VIGIL" record diff "$OUT/run-$v/run.vrec" "$OUT/launch-$v/run.vrec" >/dev/null && echo yes || echo no)
  printf "%-14s %10.0f/s %10.1f/s %7.0fx %10s\n" $v "$a" "$b" "$(python3 -c "print($a/$b)")" "$eq"
done
echo
printf "free-running at %s Hz, central: planner->agent command latency median %s us, p99 %s us (%s commands)\n" "$RATE" \
  "$(field "$OUT/free.json" "round(d['command_latency_us']['median'])")" \
  "$(field "$OUT/free.json" "round(d['command_latency_us']['p99'])")" \
  "$(field "$OUT/free.json" "d['command_latency_us']['count']")"
