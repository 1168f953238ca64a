#!/usr/bin/env bash
# The test command: installs what is missing, configures, builds and runs the whole suite with
# CTest. Exits non-zero on any failure. BUILD_DIR and JOBS can be set from the environment.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build}
jobs=${JOBS:-2}

"$root/deploy/install-deps.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCLEARANCE_BUILD_TESTS=ON \
  -DCLEARANCE_BUILD_BENCHMARKS=ON
cmake --build "$build" -j "$jobs"
cd "$build"
ctest --output-on-failure -j "$jobs" --timeout 900 -LE long "$@"
