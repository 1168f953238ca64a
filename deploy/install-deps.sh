#!/usr/bin/env bash
# Installs every Debian 12 package Clearance needs to build and test. Idempotent and
# non-interactive: when everything is already there it only checks and returns.
set -euo pipefail

# Build and run time.
runtime=(
  build-essential cmake pkg-config python3
  libeigen3-dev liburdfdom-dev libtinyxml2-dev libassimp-dev libyaml-cpp-dev libqhull-dev
  nlohmann-json3-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools  # DDS; fastdds-tools: `fastdds shm clean`
  zlib1g-dev  # assimp's CMake config links /usr/lib/.../libz.so but libassimp-dev does not depend on it
)
# Tests, benchmarks and their oracles (KDL for kinematics, FCL for convex distances, Cyclone DDS
# as an independent DDS peer and IDL compiler).
testing=(
  libgtest-dev libgmock-dev libbenchmark-dev
  liborocos-kdl-dev libkdl-parser-dev libfcl-dev libccd-dev
  cyclonedds-dev cyclonedds-tools
)

wanted=("${runtime[@]}")
if [[ "${1:-}" != "--runtime-only" ]]; then wanted+=("${testing[@]}"); fi

missing=()
for pkg in "${wanted[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$pkg")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#wanted[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
