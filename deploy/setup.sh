#!/usr/bin/env bash
# Installs every Debian 12 package vigil needs to build, test and run. Safe to run twice:
# packages already installed are skipped, and nothing is downloaded when all are present.
# clang, its sanitizer and libFuzzer runtimes (libclang-rt-14-dev) and llvm (llvm-symbolizer, for
# the reports' line numbers) are for deploy/sanitize.sh and deploy/fuzz.sh; iproute2 (`ip`) for
# the DDS process set the tsan job runs in a network namespace of its own; cyclonedds-dev and
# cyclonedds-tools (Eclipse Cyclone DDS and its idlc) for tools/external_agent_cyclone, the
# external agent on another vendor's DDS, and its test.
#   usage: deploy/setup.sh            (as root, or with sudo available)
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build ccache git pkg-config
  libeigen3-dev libnlopt-cxx-dev
  libprotobuf-dev protobuf-compiler
  libfastrtps-dev fastddsgen fastdds-tools libssl-dev zlib1g-dev
  libspdlog-dev nlohmann-json3-dev
  coinor-libclp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox
  python3 python3-protobuf
  clang-format clang-tidy
  libcpp-httplib-dev iproute2 chromium curl
  clang libclang-rt-14-dev llvm
  cyclonedds-dev cyclonedds-tools
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Test-only Node packages: tests/mcap reads `vigil record export --mcap` files with @mcap/core,
# MCAP's own reader (README, "Libraries"); nothing vigil builds or runs needs them.
# `npm ci` installs exactly tests/mcap/package-lock.json into tests/mcap/node_modules.
install_test_node_modules() {
  local dir="tests/mcap"
  if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
    # A machine without Node gets Debian's (a NodeSource node, where present, is left alone:
    # Debian's npm conflicts with it).
    local sudo=""
    [ "$(id -u)" -ne 0 ] && command -v sudo >/dev/null 2>&1 && sudo="sudo"
    echo "setup: installing Debian's nodejs and npm (test-only: the MCAP reader test)"
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends nodejs npm \
      >/dev/null || true
  fi
  if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
    echo "setup: node/npm not found: the MCAP reader test (McapExport.McapCore*) will be skipped"
    return 0
  fi
  if (cd "$dir" && npm ls --depth=0 >/dev/null 2>&1); then
    echo "setup: $dir/node_modules is installed (test-only @mcap/core, protobufjs)"
    return 0
  fi
  echo "setup: npm ci in $dir (test-only @mcap/core, protobufjs)"
  # Not fatal: the main job needs none of it; the test says it is skipped and why.
  (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error) ||
    echo "setup: npm ci failed in $dir (no network to the npm registry?): the MCAP reader test" \
      "(McapExport.McapCore*) will be skipped" >&2
}
cd "$(dirname "$0")/.."

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages are installed"
  install_test_node_modules
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1
  fi
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq || { echo "setup: apt-get update failed (no network to Debian's mirrors?)" >&2; exit 1; }
if ! $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"; then
  for p in "${missing[@]}"; do
    if ! apt-cache show "$p" >/dev/null 2>&1; then
      echo "setup: package '$p' is not available from the configured Debian sources" >&2
    fi
  done
  echo "setup: apt-get install failed for: ${missing[*]}" >&2
  exit 1
fi
install_test_node_modules
echo "setup: done"
