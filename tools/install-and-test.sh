#!/usr/bin/env bash
# Fresh Debian 12 machine, as root: install what the build needs from Debian's
# packages, fetch the LAMMPS headers, build, and run every test (CTest), against
# both supported LAMMPS versions:
#   29 Sep 2021  Debian 12's lammps/liblammps-dev/python3-lammps      build tree: BUILD
#   4 Feb 2025   built from Debian 13's source (tools/build-lammps.sh),
#                cached in BUILD/lammps-4Feb2025                        build tree: BUILD/asphtribo-4Feb2025
# usage: bash tools/install-and-test.sh [build-dir]     (default: build)
#   ASPHTRIBO_VERSIONS="2021 2025" (default) selects the versions to test.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
versions=${ASPHTRIBO_VERSIONS:-2021 2025}

pkgs="lammps liblammps-dev python3-lammps libopenmpi-dev openmpi-bin libeigen3-dev
      libgtest-dev cmake g++ make python3-numpy python3-pytest python3-matplotlib xz-utils
      dpkg-dev"
missing=$(for p in $pkgs; do dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q "ok installed" || echo "$p"; done)
if [ -n "$missing" ]; then
  echo "install-and-test: installing $missing"
  if [ "$(id -u)" -ne 0 ]; then echo "install-and-test: need root to apt-get install" >&2; exit 1; fi
  apt-get update -q
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q $missing
fi

t0=$(date +%s)
status=0
for v in $versions; do
  case "$v" in
    2021)
      echo "install-and-test: === LAMMPS 29 Sep 2021 (Debian 12) in $build ==="
      # prefix /usr: the Debian package's test (foundation.test_debian_package) makes
      # the .deb of this build, which Debian installs into /usr
      cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=/usr
      cmake --build "$build" -j "$(nproc)"
      (cd "$build" && ctest --output-on-failure -j 2) || status=1
      # the loop benchmark (bench/loop_bench.py) is built on request only: that it builds
      # and runs (not how fast; LAMMPS-free, so once)
      { cmake --build "$build" --target asph_loop_bench -j "$(nproc)" &&
        "$build/asph_loop_bench" 4 mixed 1; } || status=1
      ;;
    2025)
      echo "install-and-test: === LAMMPS 4 Feb 2025 (Debian 13's source) in $build/asphtribo-4Feb2025 ==="
      lmp25="$build/lammps-4Feb2025"
      bash tools/build-lammps.sh "$lmp25" 20250204+dfsg.1-2 trixie
      lmp25=$(cd "$lmp25" && pwd)
      cmake -S . -B "$build/asphtribo-4Feb2025" -DCMAKE_BUILD_TYPE=Release \
        -DLAMMPS_SOURCE_DIR="$lmp25/source/lammps" -DLAMMPS_LIBRARY="$lmp25/build/liblammps.so" \
        -DASPHTRIBO_PLUGIN_HOST_LMP="$lmp25/build/lmp" -DLAMMPS_PYTHON_DIR="$lmp25/python"
      cmake --build "$build/asphtribo-4Feb2025" -j "$(nproc)"
      (cd "$build/asphtribo-4Feb2025" && ctest --output-on-failure -j 2) || status=1
      ;;
    *) echo "install-and-test: unknown version '$v' (2021, 2025)" >&2; exit 2;;
  esac
  echo "install-and-test: $v done, $(( $(date +%s) - t0 )) s since the first build"
done
exit $status
