#!/usr/bin/env bash
# The main job: sets up, builds and runs vigil's DDS process set on the shipped visitation-team
# scenario (world, 6 sensors, 2 UAV agents, planner, logger: 11 processes on one host), which ends
# with out/launch/{run.vrec,manifest.json} and a printed summary; then the report's plots.
#   usage: deploy/main.sh
set -euo pipefail
cd "$(dirname "$0")/.."
# Only what the job runs: the `vigil` command and the process executables `vigil launch` starts
# (target vigil_processes, services/bin); the tests and benchmarks are deploy/test.sh's.
bash deploy/setup.sh
bash deploy/build.sh vigil vigil_processes
BUILD_DIR=${VIGIL_BUILD_DIR:-build}
"$BUILD_DIR/tools/vigil" launch sim/scenarios/visitation-team.json --out out/launch
"$BUILD_DIR/tools/vigil" report out/launch/run.vrec --out out/launch/report
