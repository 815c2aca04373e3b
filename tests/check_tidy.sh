#!/usr/bin/env bash
# ctest `clang_tidy` (label style): runs the root .clang-tidy checks over vigil's own translation
# units in DIRS, as the build compiles them (BUILD_DIR/compile_commands.json), two at a time.
# Every finding is an error (WarningsAsErrors in .clang-tidy); fails naming the files. Exits 77
# (ctest's SKIP_RETURN_CODE) only when clang-tidy / run-clang-tidy are not installed.
# A clean result is remembered per translation unit under a key of everything the verdict depends
# on (tests/tidy_keys.py: clang-tidy's version, .clang-tidy, the compile command and the
# preprocessed file with every header it includes), so only files whose key changed are checked
# again; findings are never remembered. At ~11 s of CPU per file this is what keeps the test
# phase short when little changed.
#   usage: tests/check_tidy.sh SOURCE_ROOT BUILD_DIR DIR...
#   env:   VIGIL_TIDY_CACHE  the folder of remembered clean results
#                            (default ${XDG_CACHE_HOME:-~/.cache}/vigil/clang-tidy; "off": none)
#          VIGIL_TIDY_JOBS   clang-tidy processes at a time (2)
set -uo pipefail
root=${1:?usage: check_tidy.sh SOURCE_ROOT BUILD_DIR DIR...}
build=${2:?usage: check_tidy.sh SOURCE_ROOT BUILD_DIR DIR...}
shift 2
dirs=("$@")
[ ${#dirs[@]} -gt 0 ] || { echo "clang_tidy: no source directories given" >&2; exit 1; }
tidy=$(command -v clang-tidy || command -v clang-tidy-14 || true)
runner=$(command -v run-clang-tidy || command -v run-clang-tidy-14 || true)
if [ -z "$tidy" ] || [ -z "$runner" ]; then
  echo "clang_tidy: SKIPPED: clang-tidy / run-clang-tidy are not installed (deploy/setup.sh installs them)"
  exit 77
fi
if [ ! -f "$build/compile_commands.json" ]; then
  echo "clang_tidy: $build/compile_commands.json is missing (CMAKE_EXPORT_COMPILE_COMMANDS)" >&2
  exit 1
fi
root=$(cd "$root" && pwd)
regex="^$root/($(IFS='|'; echo "${dirs[*]}"))/.*\\.cc\$"
log=$(mktemp)
keys=$(mktemp)
trap 'rm -f "$log" "$keys"' EXIT
start=$(date +%s)
jobs=${VIGIL_TIDY_JOBS:-2}
cache=${VIGIL_TIDY_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/vigil/clang-tidy}
todo_regex=$regex
remembered=0
if [ "$cache" != off ] && command -v python3 >/dev/null; then
  python3 "$(dirname "$0")/tidy_keys.py" "$root" "$build" "$regex" "$tidy" "$jobs" >"$keys" || : >"$keys"
  todo=()
  while read -r key file; do
    if [ -f "$cache/$key" ]; then remembered=$((remembered + 1)); else todo+=("$file"); fi
  done <"$keys"
  # Files the key step could not preprocess are checked as well.
  mapfile -t all < <(python3 -c 'import json,re,sys
for e in json.load(open(sys.argv[1])):
    if re.search(sys.argv[2], e["file"]): print(e["file"])' "$build/compile_commands.json" "$regex")
  for file in "${all[@]}"; do
    grep -qF " $file" "$keys" || todo+=("$file")
  done
  if [ ${#todo[@]} -eq 0 ]; then
    echo "clang_tidy: no findings in ${dirs[*]} ($remembered files unchanged since a clean run," \
      "remembered in $cache; $(($(date +%s) - start))s)"
    exit 0
  fi
  todo_regex="^($(printf '%s\n' "${todo[@]}" | sed 's/[.+]/\\&/g' | paste -sd'|'))\$"
fi
# -Wno-unknown-warning-option: the database holds GCC's flags; -Wno-error: compiler warnings are
# GCC's business (VIGIL_WERROR), only the .clang-tidy checks count here.
"$runner" -quiet -j "$jobs" -p "$build" -clang-tidy-binary "$tidy" \
  -extra-arg=-Wno-unknown-warning-option -extra-arg=-Wno-error "$todo_regex" >"$log" 2>&1
status=$?
took=$(($(date +%s) - start))
sed -i 's/\x1b\[[0-9;]*m//g' "$log"  # run-clang-tidy 14 always passes --use-color
mapfile -t bad < <(sed -n 's/^\([^: ]*\):[0-9]*:[0-9]*: error: .*/\1/p' "$log" | sort -u)
if [ $status -ne 0 ] || [ ${#bad[@]} -ne 0 ]; then
  grep -E ': (error|warning): ' "$log" | sort -u
  if [ ${#bad[@]} -ne 0 ]; then
    echo "clang_tidy: findings in ${#bad[@]} files (${took}s):"
    printf '  %s\n' "${bad[@]}"
  else
    echo "clang_tidy: run-clang-tidy failed (exit $status) without a finding; its output:"
    cat "$log"
  fi
  exit 1
fi
if [ -s "$keys" ]; then
  # Remember the clean files of this run (a file's key names its exact inputs).
  mkdir -p "$cache" && while read -r key file; do : >"$cache/$key"; done <"$keys"
fi
echo "clang_tidy: no findings in ${dirs[*]} (${took}s, $tidy; $remembered of them unchanged since" \
  "a clean run)"
