#!/usr/bin/env bash
# ctest `clang_tidy` (label style): runs the root .clang-tidy checks over vigil's own translation
# units in DIRS, as the build compiles them (BUILD_DIR/compile_commands.json), two at a time.
# Every finding is an error (WarningsAsErrors in .clang-tidy); fails naming the files. Exits 77
# (ctest's SKIP_RETURN_CODE) only when clang-tidy / run-clang-tidy are not installed.
#   usage: tests/check_tidy.sh SOURCE_ROOT BUILD_DIR DIR...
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
trap 'rm -f "$log"' EXIT
start=$(date +%s)
# -Wno-unknown-warning-option: the database holds GCC's flags; -Wno-error: compiler warnings are
# GCC's business (VIGIL_WERROR), only the .clang-tidy checks count here.
"$runner" -quiet -j "${VIGIL_TIDY_JOBS:-2}" -p "$build" -clang-tidy-binary "$tidy" \
  -extra-arg=-Wno-unknown-warning-option -extra-arg=-Wno-error "$regex" >"$log" 2>&1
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
echo "clang_tidy: no findings in ${dirs[*]} (${took}s, $tidy)"
