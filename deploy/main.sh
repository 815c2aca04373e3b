#!/usr/bin/env bash
# The main job: sets up, builds and runs vigil. Until the DDS process set lands this is the
# persistent visitation of seed §3.1 on example A (two-step max-min heuristic), writing
# out/visit/{trace.csv,slack.png,result.json} and printing the outcome.
#   usage: deploy/main.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/setup.sh && bash deploy/build.sh
BUILD_DIR=${VIGIL_BUILD_DIR:-build}
mkdir -p out/visit
"$BUILD_DIR/tools/vigil" visit sim/scenarios/visitation-A.json --heuristic mm2 --csv out/visit/trace.csv --plot out/visit/slack.png --json out/visit/result.json
