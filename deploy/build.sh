#!/usr/bin/env bash
# Configures and builds vigil into build/ (Ninja, ccache when present). Incremental on re-runs.
#   usage: deploy/build.sh [TARGET...] [-- extra cmake args]
# With no TARGET everything is built (tests and benchmarks included, what deploy/test.sh needs);
# deploy/main.sh names only the targets the main job runs. The cmake args apply to the first
# configure of BUILD_DIR only.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${VIGIL_BUILD_DIR:-build}
JOBS=${VIGIL_JOBS:-2}
targets=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  targets+=("$1")
  shift
done
[ "${1:-}" = "--" ] && shift
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@"
fi
if [ ${#targets[@]} -eq 0 ]; then
  cmake --build "$BUILD_DIR" -j "$JOBS"
else
  cmake --build "$BUILD_DIR" -j "$JOBS" --target "${targets[@]}"
fi
