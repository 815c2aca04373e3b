#!/usr/bin/env bash
# libFuzzer over every fuzz target (tests/fuzz/*_fuzz.cc), by hand (not in CI): configures
# build-fuzz/ with clang and -DVIGIL_LIBFUZZER=ON (each target a libFuzzer binary, everything under
# ASan + UBSan and coverage), builds the fuzz targets only, fuzzes each for SECONDS from its seed
# corpus (tests/fuzz/corpus/<dir>, what the target's SeedCorpusDir() names) and prints a table of
# runs and exec/s. New inputs go to build-fuzz/fuzz-corpus/<target>/ (kept between runs, never
# the source tree); a crash, leak or timeout leaves its input in build-fuzz/fuzz-artifacts/ and
# fails the script. Run one target alone: deploy/fuzz.sh 60 scenario_fuzz.
#   usage: deploy/fuzz.sh [SECONDS (30)] [TARGET...]
#   env:   VIGIL_JOBS (2), VIGIL_SANITIZE_CXX (clang++)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
[ $# -gt 0 ] && shift
JOBS=${VIGIL_JOBS:-2}
CXX_FUZZ=${VIGIL_SANITIZE_CXX:-clang++}
dir=build-fuzz
if ! command -v "$CXX_FUZZ" >/dev/null; then
  echo "fuzz: no $CXX_FUZZ (deploy/setup.sh installs clang and its libFuzzer)" >&2
  exit 1
fi

if [ $# -gt 0 ]; then
  targets=("$@")
else
  targets=()
  for f in tests/fuzz/*_fuzz.cc; do targets+=("$(basename "$f" .cc)"); done
fi

if [ ! -f "$dir/build.ninja" ]; then
  # -O1: the fuzzing speed matters here, not the compile time. Warnings are the GCC build's job.
  cmake -S . -B "$dir" -G Ninja -DCMAKE_CXX_COMPILER="$CXX_FUZZ" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DVIGIL_LIBFUZZER=ON -DVIGIL_BUILD_BENCHMARKS=OFF \
    -DVIGIL_WERROR=OFF
fi
start=$(date +%s)
cmake --build "$dir" -j "$JOBS" --target "${targets[@]}"
echo "fuzz: built ${#targets[@]} targets in $(($(date +%s) - start)) s"

artifacts="$dir/fuzz-artifacts"
mkdir -p "$artifacts"
export ASAN_OPTIONS="detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
rows=()
failed=()
for t in "${targets[@]}"; do
  src="tests/fuzz/$t.cc"
  seeds=$(sed -n 's/.*SeedCorpusDir() *{ *return *"\([^"]*\)".*/\1/p' "$src")
  if [ -z "$seeds" ] || [ ! -d "$seeds" ]; then
    echo "fuzz: $src names no seed corpus directory" >&2
    exit 1
  fi
  work="$dir/fuzz-corpus/$t"
  mkdir -p "$work"
  log="$dir/fuzz-$t.log"
  # -timeout: one input slower than 10 s is a finding (every target budgets its solver).
  # -rss_limit_mb: ASan's shadow memory on top of what an input needs.
  echo "fuzz: $t for $seconds s ($seeds -> $work)"
  st=0
  "$dir/tests/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 \
    -artifact_prefix="$artifacts/$t-" "$work" "$seeds" >"$log" 2>&1 || st=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -1)
  units=$(find "$work" -type f | wc -l)
  result=ok
  if [ $st -ne 0 ]; then
    result="FAILED (exit $st, $log)"
    failed+=("$t")
    grep -m 5 -E "ERROR|SUMMARY|Test unit written" "$log" >&2 || true
  fi
  rows+=("$(printf '| %-18s | %7s | %9s | %7s | %7s | %6s | %s |' "$t" "$seconds" "${runs:-?}" \
    "${rate:-?}" "$units" "${rss:-?}" "$result")")
done

echo
printf '| %-18s | %7s | %9s | %7s | %7s | %6s | %s |\n' target seconds runs "exec/s" corpus "rss MB" result
printf '|%s|%s|%s|%s|%s|%s|%s|\n' "--------------------" "---------" "-----------" "---------" \
  "---------" "--------" "--------"
printf '%s\n' "${rows[@]}"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: findings in ${failed[*]} (inputs in $artifacts/)" >&2
  exit 1
fi
