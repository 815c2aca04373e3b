#!/usr/bin/env bash
# Benchmark of the runtime, printed as tables (docs/runtime.md, "Cost and scale", has the figures):
#  1. sets of 11, 27, 51 and 101 processes (6/20/40/88 stationary agents, 2/4/8/10 UAVs; one
#     process per sensor), and the same scenarios packed as `vigil launch` packs them when the
#     scenario leaves runtime.sensors_per_process out: steps/s in one process (`vigil run
#     --in-process`) against the DDS lock-step loop (Clock 0 to the final Clock), the set's CPU and
#     context switches per step (its processes, from /proc, as the launcher measures them),
#     start-up time (launch to Clock 0) and whether the recordings are equal;
#  2. `visitation-team` in both variants, and the planner-to-agent command latency (median, p99)
#     in free-running mode.
# Noisy on a shared machine: compare figures of one run.
#   usage: tools/bench_runtime.sh [--sizes 11,27,51,101] [--quick] [--domain D] [--secure]
#                                 [--profile FILE] [--launch-option OPT] [--out DIR]
#   --quick: fewer steps per set (a smoke run); --secure: the sets run with DDS Security
#   (a per-run PKI each), plain otherwise; --profile: another Fast DDS profile; --launch-option:
#   more options for every `vigil launch`, split at spaces (repeatable, e.g.
#   --launch-option "--discovery-server 127.0.0.1:11811"). Writes runtime-bench.csv in the output directory
#   (kept with --out DIR, else a temporary one).
set -euo pipefail
cd "$(dirname "$0")/.."
SIZES=11,27,51,101
DOMAIN=140
QUICK=0
SECURITY=--insecure
KEEP=
EXTRA=()
while [ $# -gt 0 ]; do
  case "$1" in
    --sizes) SIZES=$2; shift 2 ;;
    --domain) DOMAIN=$2; shift 2 ;;
    --quick) QUICK=1; shift ;;
    --secure) SECURITY=; shift ;;
    --out) KEEP=$2; shift 2 ;;
    --profile) EXTRA+=(--profile "$2"); shift 2 ;;
    --launch-option) read -ra words <<< "$2"; EXTRA+=("${words[@]}"); shift 2 ;;
    *) echo "bench_runtime.sh: unknown option '$1' (see the usage at the top of the file)" >&2; exit 2 ;;
  esac
done
VIGIL=${VIGIL:-build/tools/vigil}
if [ -n "$KEEP" ]; then OUT=$KEEP; mkdir -p "$OUT"; else OUT=$(mktemp -d /tmp/vigil-bench.XXXXXX); trap 'rm -rf "$OUT"' EXIT; fi
field() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

# A visitation-team scenario with `n` stationary agents on a grid and `m` UAVs; `per` = 0 leaves
# runtime.sensors_per_process out (the launcher chooses), else fixes it.
make_scenario() {  # n m per steps file
  python3 - "$@" <<'EOF'
import json, math, sys
n, m, per, steps, path = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
side = math.ceil(math.sqrt(n))
st = [{"id": i + 1, "name": f"s{i + 1}",
       "position": {"x": 10 + 80 * (i % side) / max(1, side - 1), "y": 10 + 80 * (i // side) / max(1, side - 1)},
       "deadline": 400} for i in range(n)]
mob = [{"id": j + 1, "name": f"uav{j + 1}", "speed": 10, "fuel_capacity": 400, "consumption_rate": 1}
       for j in range(m)]
rt = {"mission": "visitation-team", "variant": "central", "step": 0.1, "mission_time": steps / 10,
      "heuristic": "edf", "fuel_reserve": 1}
if per > 0:
    rt["sensors_per_process"] = per
json.dump({"name": f"bench-{n}x{m}", "description": "vigil bench_runtime.sh", "seed": 7,
           "stationary": st, "mobile": mob,
           "depots": [{"id": 1, "name": "base", "position": {"x": 50, "y": 50}, "price": 1, "is_base": True}],
           "runtime": rt}, open(path, "w"), indent=1)
EOF
}

CSV=$OUT/runtime-bench.csv
echo "processes,sensors,agents,sensors_per_process,steps,inprocess_steps_per_s,dds_steps_per_s,ratio,cpu_ms_per_step,switches_per_step,startup_s,equal" > "$CSV"
printf "%-10s %-9s %6s %12s %10s %6s %12s %14s %9s %6s\n" processes "sensors" steps "in-process" DDS ratio "CPU ms/step" "switches/step" "start-up" equal
run_set() {  # n m per steps
  local n=$1 m=$2 per=$3 steps=$4 tag=$1x$2p$3
  make_scenario "$n" "$m" "$per" "$steps" "$OUT/$tag.json"
  "$VIGIL" run "$OUT/$tag.json" --in-process --quiet --out "$OUT/$tag-one" --json "$OUT/$tag-one.json" >/dev/null
  if ! "$VIGIL" launch "$OUT/$tag.json" --domain "$DOMAIN" $SECURITY --discovery-timeout 120 "${EXTRA[@]}" \
      --out "$OUT/$tag-dds" --json "$OUT/$tag-dds.json" >"$OUT/$tag-dds.out" 2>"$OUT/$tag-dds.err"; then
    printf "%-10s %-9s launch failed: %s\n" "?" "$n" "$(tail -n 2 "$OUT/$tag-dds.err" | tr '\n' ' ')"
    return 0
  fi
  local procs a b cpu sw up per_used eq
  procs=$(field "$OUT/$tag-dds.json" "d['processes']")
  per_used=$(field "$OUT/$tag-dds.json" "d['sensors_per_process']")
  a=$(field "$OUT/$tag-one.json" "d['steps_per_second']")
  b=$(field "$OUT/$tag-dds.json" "d['stepping_steps_per_second']")
  cpu=$(field "$OUT/$tag-dds.json" "d['lockstep_cost']['cpu_ms_per_step']")
  sw=$(field "$OUT/$tag-dds.json" "d['lockstep_cost']['context_switches_per_step']")
  up=$(field "$OUT/$tag-dds.json" "d['startup_seconds']")
  eq=$("$VIGIL" record diff "$OUT/$tag-one/run.vrec" "$OUT/$tag-dds/run.vrec" >/dev/null && echo yes || echo no)
  printf "%-10s %-9s %6s %10.0f/s %8.1f/s %5.0fx %12.2f %14.0f %8.1fs %6s\n" "$procs" "$n/$per_used" "$steps" \
    "$a" "$b" "$(python3 -c "print($a/$b)")" "$cpu" "$sw" "$up" "$eq"
  echo "$procs,$n,$m,$per_used,$steps,$a,$b,$(python3 -c "print($a/$b)"),$cpu,$sw,$up,$eq" >> "$CSV"
}
IFS=, read -ra WANT <<< "$SIZES"
for size in "${WANT[@]}"; do
  case "$size" in
    11) n=6; m=2; steps=1000 ;;
    27) n=20; m=4; steps=500 ;;
    51) n=40; m=8; steps=300 ;;
    101) n=88; m=10; steps=150 ;;
    *) echo "bench_runtime.sh: size $size is not one of 11, 27, 51, 101" >&2; exit 2 ;;
  esac
  [ "$QUICK" = 1 ] && steps=$((steps / 5))
  run_set $n $m 1 $steps
  [ "$n" -gt 8 ] && run_set $n $m 0 $steps
done
echo "(sensors: stationary agents / per vigil-sensor process; CSV: $CSV)"
echo

SCENARIO=sim/scenarios/visitation-team.json
T=$([ "$QUICK" = 1 ] && echo 20 || echo 100)
# One domain per set: a set that has just left can still be seen on its domain for a moment, and
# the next set's world would then refuse the domain as in use.
launch() {  # name domain options...
  local name=$1 domain=$2; shift 2
  if ! "$VIGIL" launch "$SCENARIO" --domain "$domain" $SECURITY "${EXTRA[@]}" --out "$OUT/$name" "$@" >"$OUT/$name.log" 2>&1; then
    echo "bench_runtime.sh: vigil launch ($name) failed; its output:" >&2; tail -5 "$OUT/$name.log" >&2; exit 1
  fi
}
for v in central decentralized; do
  "$VIGIL" run "$SCENARIO" --in-process --quiet --variant $v --mission-time "$T" --out "$OUT/run-$v" --json "$OUT/run-$v.json" >/dev/null
  launch "launch-$v" $((DOMAIN + $([ $v = central ] && echo 1 || echo 2))) --variant $v --mission-time "$T" --json "$OUT/launch-$v.json"
done
launch free $((DOMAIN + 3)) --variant central --mission-time "$T" --rate 200
"$VIGIL" report "$OUT/free/run.vrec" --out "$OUT/free-report" --json "$OUT/free.json" >/dev/null
printf "%-14s %12s %12s %8s %10s\n" variant "in-process" "DDS" ratio "equal rec"
for v in central decentralized; do
  a=$(field "$OUT/run-$v.json" "d['steps_per_second']"); b=$(field "$OUT/launch-$v.json" "d['stepping_steps_per_second']")
  eq=$("$VIGIL" record diff "$OUT/run-$v/run.vrec" "$OUT/launch-$v/run.vrec" >/dev/null && echo yes || echo no)
  printf "%-14s %10.0f/s %10.1f/s %7.0fx %10s\n" $v "$a" "$b" "$(python3 -c "print($a/$b)")" "$eq"
done
echo
printf "free-running at 200 Hz, central: planner->agent command latency median %s us, p99 %s us (%s commands)\n" \
  "$(field "$OUT/free.json" "round(d['command_latency_us']['median'])")" \
  "$(field "$OUT/free.json" "round(d['command_latency_us']['p99'])")" \
  "$(field "$OUT/free.json" "d['command_latency_us']['count']")"
