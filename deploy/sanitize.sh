#!/usr/bin/env bash
# Sanitizer builds (.ci/run runs both after deploy/test.sh; see docs/development.md).
#   asan: build-asan/, ASan + UBSan (fatal), the unit tests (every ctest label but dds and style)
#         and the fuzz targets, which replay their seed corpora and 20000 mutations of them.
#   tsan: build-tsan/, TSan over the threads: ParallelFor (sim/monte_carlo), the pursuit sweep,
#         the placement study, and a DDS process set (services/dds: Fast DDS listener threads
#         against the process loops), flown once and compared with its in-process twin.
# Both use clang (half GCC's compile time under ASan + UBSan) and build only the targets their
# tests need, at -O0 -g1 but vigil_core, vigil_sim and vigil_io at -O1 (the code the tests spend
# their time in): -O0 halves the compile time of -O1 under ASan. A sanitizer report fails the job: ASan and
# UBSan abort the process, every report is also written to BUILD/sanitizer-reports/ and any file
# there fails it (TSan keeps running after a report).
#   asan-fuzz: the fuzz targets of asan alone, in build-asan/ (what CI runs: see .ci/run).
#   usage: deploy/sanitize.sh asan|asan-fuzz|tsan
#   env:   VIGIL_JOBS (2), VIGIL_SANITIZE_CXX (clang++), VIGIL_SANITIZE_DOMAIN (the DDS domain of
#          the tsan process set, 231), VIGIL_ISOLATE (1: the process set runs in its own network
#          namespace and /dev/shm when root; 0: on the host network)
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-}
JOBS=${VIGIL_JOBS:-2}
root=$(pwd)

# Areas (= ctest labels) of every tests/<area>/ with *_test.cc, but the DDS process sets.
unit_areas() {
  local d area
  for d in tests/*/; do
    area=$(basename "$d")
    [ "$area" = dds ] && continue
    if compgen -G "$d*_test.cc" >/dev/null; then echo "$area"; fi
  done
}
unit_test_targets() {
  local area
  for area in $(unit_areas); do echo "vigil_test_$area"; done
}
fuzz_targets() {
  local f
  for f in tests/fuzz/*_fuzz.cc; do basename "$f" .cc; done
}

case "$kind" in
  asan)
    dir=build-asan
    sanitize=address,undefined
    mapfile -t targets < <(echo vigil; unit_test_targets; fuzz_targets)
    ;;
  asan-fuzz)
    # The fuzz targets alone (CI's asan job): they link vigil_tools_common and what is below it,
    # not the DDS library, the `vigil` command nor the test executables. Same build directory and
    # flags as asan, so a later `asan` reuses every object.
    dir=build-asan
    sanitize=address,undefined
    mapfile -t targets < <(fuzz_targets)
    ;;
  tsan)
    dir=build-tsan
    sanitize=thread
    targets=(vigil vigil_processes vigil_test_tsan)
    ;;
  *)
    echo "usage: deploy/sanitize.sh asan|asan-fuzz|tsan" >&2
    exit 2
    ;;
esac

CXX_SAN=${VIGIL_SANITIZE_CXX:-clang++}
if ! command -v "$CXX_SAN" >/dev/null; then
  echo "sanitize: no $CXX_SAN (deploy/setup.sh installs clang)" >&2
  exit 1
fi
reports="$root/$dir/sanitizer-reports"
if [ ! -f "$dir/build.ninja" ]; then
  # Warnings are checked by the GCC build (deploy/test.sh); clang warns about other things.
  cmake -S . -B "$dir" -G Ninja -DCMAKE_CXX_COMPILER="$CXX_SAN" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O0 -g1" -DVIGIL_HOT_FLAGS=-O1 -DVIGIL_SANITIZE="$sanitize" \
    -DVIGIL_BUILD_BENCHMARKS=OFF -DVIGIL_WERROR=OFF
fi
start=$(date +%s)
cmake --build "$dir" -j "$JOBS" --target "${targets[@]}"
echo "sanitize $kind: built ${#targets[@]} targets in $(($(date +%s) - start)) s"

rm -rf "$reports"
mkdir -p "$reports"
# Fails naming every report file a sanitizer left (TSan keeps running after a report).
check_reports() {
  if compgen -G "$reports/*" >/dev/null; then
    echo "sanitize $kind: sanitizer reports in $reports:" >&2
    for f in "$reports"/*; do
      echo "== $f" >&2
      head -60 "$f" >&2
    done
    return 1
  fi
}

# Runs a command that opens DDS participants. As root (CI, or by hand with sudo) in a network
# namespace of its own with a private /dev/shm, so that no other DDS process on the machine (and
# no other job's domain) can meet it; otherwise (not root, or a container that refuses unshare)
# on the host network, on VIGIL_SANITIZE_DOMAIN.
isolated() {
  if [ "${VIGIL_ISOLATE:-1}" = 1 ] && [ "$(id -u)" = 0 ] && command -v ip >/dev/null &&
    unshare --net --mount -- true 2>/dev/null; then
    unshare --net --mount -- sh -c 'mount -t tmpfs none /dev/shm && ip link set lo up && exec "$@"' \
      sh "$@"
  else
    echo "sanitize: running the DDS process set on the host network (domain $domain)" >&2
    "$@"
  fi
}

start=$(date +%s)
status=0
case "$kind" in
  asan | asan-fuzz)
    # log_path: reports of every process (the tests and the `vigil` they run) land in files.
    export ASAN_OPTIONS="log_path=$reports/asan:detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1"
    export UBSAN_OPTIONS="log_path=$reports/ubsan:print_stacktrace=1:halt_on_error=1"
    # By label, so that the placeholder test of the unbuilt vigil_test_dds (no label) stays out.
    # PursuitFindings.* are Monte Carlo studies of the seed's findings, not unit tests: each ran
    # > 3 min under ASan at -O1; the pursuit code they drive is covered by the other pursuit tests.
    labels="^($(unit_areas | paste -sd '|')|fuzz)\$"
    [ "$kind" = asan-fuzz ] && labels='^fuzz$'
    ctest --test-dir "$dir" --output-on-failure --no-tests=error -j "$JOBS" --timeout 900 -L "$labels" \
      -E '^PursuitFindings\.' || status=$?
    ;;
  tsan)
    domain=${VIGIL_SANITIZE_DOMAIN:-231}
    # log_path: every instrumented process (the tests, `vigil`, the DDS processes it launches)
    # writes its reports to its own file; exitcode=66 also fails the process itself.
    # clang 14's TSan misses pthread_mutex_clocklock / pthread_cond_clockwait (Fast DDS and
    # libstdc++'s timed waits use them): the shim turns them into calls it intercepts.
    "$CXX_SAN" -shared -fPIC -O1 -o "$dir/libvigil_tsan_clock.so" deploy/tsan_clock_shim.cc
    export LD_PRELOAD="$root/$dir/libvigil_tsan_clock.so"
    export TSAN_OPTIONS="suppressions=$root/deploy/tsan.supp:log_path=$reports/tsan:exitcode=66:second_deadlock_stack=1:history_size=4"
    # vigil_test_tsan: ParallelFor.*, SweepCli.*, PlaceCli.* (tests/CMakeLists.txt).
    ctest --test-dir "$dir" --output-on-failure --no-tests=error -j "$JOBS" --timeout 900 \
      -L '^tsan$' -R '^tsan\.(ParallelFor\.|SweepCli\.|PlaceCli\.StudyIs)' || status=$?
    out="$dir/tsan-launch"
    rm -rf "$out"
    scenario=sim/scenarios/visitation-team.json
    # --insecure: DDS Security's handshakes run in OpenSSL, which TSan does not see, and under
    # TSan on a loaded machine they made one secure set fail discovery ("refused by DDS
    # Security"); the transport's threads are the same either way (tests/dds covers security).
    # UDP only (the shipped profile without its shared-memory transport): Fast DDS's SHM
    # transport locks its segments with boost.interprocess timed spin locks, which under TSan on
    # a loaded machine timed out once ("Interprocess mutex timeout when locking", the world
    # aborted at start-up). TSan sees nothing inside Fast DDS's transports; vigil's code is the same.
    profile="$dir/vigil-udp.xml"
    sed '/<userTransports>/,/<\/userTransports>/{/vigil_shm/d}' deploy/profiles/vigil.xml >"$profile"
    if isolated "$dir/tools/vigil" launch "$scenario" --variant central --domain "$domain" \
      --mission-time 20 --discovery-timeout 120 --insecure --profile "$profile" --out "$out/dds"; then
      "$dir/tools/vigil" run "$scenario" --in-process --quiet --variant central --mission-time 20 \
        --out "$out/one" &&
        "$dir/tools/vigil" record diff "$out/one/run.vrec" "$out/dds/run.vrec" || {
        echo "sanitize tsan: the DDS run under TSan did not record what one process does" >&2
        status=1
      }
    else
      echo "sanitize tsan: the DDS process set failed under TSan (logs: $out/dds/logs)" >&2
      status=1
    fi
    ;;
esac
check_reports || status=1
echo "sanitize $kind: tests took $(($(date +%s) - start)) s, exit $status"
exit $status
