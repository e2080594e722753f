#!/usr/bin/env bash
# Fresh Debian 12 machine, as root: install what the build needs from Debian's
# packages, fetch the LAMMPS headers, build, and run every test (CTest).
# usage: bash tools/install-and-test.sh [build-dir]     (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}

pkgs="lammps liblammps-dev python3-lammps libopenmpi-dev openmpi-bin libeigen3-dev
      libgtest-dev cmake g++ make python3-numpy python3-pytest python3-matplotlib"
missing=$(for p in $pkgs; do dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q "ok installed" || echo "$p"; done)
if [ -n "$missing" ]; then
  echo "install-and-test: installing $missing"
  if [ "$(id -u)" -ne 0 ]; then echo "install-and-test: need root to apt-get install" >&2; exit 1; fi
  apt-get update -q
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q $missing
fi

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)"
cd "$build"
ctest --output-on-failure -j 2
