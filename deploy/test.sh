#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite (this is what CI runs).
#   usage: deploy/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/setup.sh
bash deploy/build.sh
BUILD_DIR=${VIGIL_BUILD_DIR:-build}
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "${VIGIL_JOBS:-2}" --timeout 600
