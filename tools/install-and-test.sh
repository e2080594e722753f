#!/usr/bin/env bash
# Fresh Debian 12 machine, as root: install what the build needs from Debian's
# packages, fetch the LAMMPS headers, build, and run every test (CTest), against
# both supported LAMMPS versions:
#   29 Sep 2021  Debian 12's lammps/liblammps-dev/python3-lammps      build tree: BUILD
#   4 Feb 2025   built from Debian 13's source (tools/build-lammps.sh),
#                cached in BUILD/lammps-4Feb2025                        build tree: BUILD/asphtribo-4Feb2025
# and then the package built into that LAMMPS as one of its packages (in-lammps:
# tools/install-into-lammps.sh on a copy of its source, static, with OPENMP and
# MOLECULE; doc/in-lammps.md)                                          build tree: BUILD/in-lammps-4Feb2025
# usage: bash tools/install-and-test.sh [build-dir]     (default: build)
#   ASPHTRIBO_VERSIONS="2021 2025 in-lammps" (default) selects the stages; in-lammps
#   compares with the 2025 stage's lmp_asph, so it needs that stage's build.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
versions=${ASPHTRIBO_VERSIONS:-2021 2025 in-lammps}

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

# the tests of the in-lammps stage: the package's own input checks, physics and example
# tests that run through an lmp, and the comparison with the plugin build
in_lammps_tests="foundation/test_in_lammps.py foundation/test_material_path.py
  examples/test_smooth.py tribo/test_errors.py physics/test_errors.py shape/test_asph_shape.py"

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
    in-lammps)
      # the same test files, pointed at LAMMPS' own lmp with the package built in; those
      # that need the Python module or the plugin skip (unittest/asph_testutil.py)
      echo "install-and-test: === ASPH-TRIBO built into LAMMPS 4 Feb 2025 (static, OPENMP, MOLECULE) in $build/in-lammps-4Feb2025 ==="
      lmp25="$build/lammps-4Feb2025"
      bash tools/build-lammps.sh "$lmp25" 20250204+dfsg.1-2 trixie
      intree="$build/in-lammps-4Feb2025"
      mkdir -p "$intree"
      intree=$(cd "$intree" && pwd)
      # a copy of the source (not its examples and docs), the package added to it
      rm -rf "$intree/lammps"
      mkdir -p "$intree/lammps"
      for d in "$lmp25"/source/lammps/*; do
        case ${d##*/} in examples|doc) ;; *) cp -a "$d" "$intree/lammps/";; esac
      done
      bash tools/install-into-lammps.sh "$intree/lammps"
      cmake -S "$intree/lammps/cmake" -B "$intree/build" -DCMAKE_BUILD_TYPE=Release \
        -DBUILD_SHARED_LIBS=OFF -DPKG_ASPH-TRIBO=ON -DPKG_OPENMP=ON -DPKG_MOLECULE=ON \
        -DBUILD_MPI=ON -DBUILD_OMP=ON -DWITH_JPEG=OFF -DWITH_PNG=OFF -DWITH_GZIP=OFF \
        -DWITH_FFMPEG=OFF -DWITH_CURL=OFF -DBUILD_TOOLS=OFF -DBUILD_DOC=OFF \
        -DDOWNLOAD_POTENTIALS=OFF >"$intree/configure.log" 2>&1 ||
        { tail -40 "$intree/configure.log" >&2; exit 1; }
      cmake --build "$intree/build" --target lmp -j "$(nproc)" >"$intree/build.log" 2>&1 ||
        { tail -40 "$intree/build.log" >&2; exit 1; }
      repo=$PWD
      plugin_lmp_asph="$(cd "$build" && pwd)/asphtribo-4Feb2025/lmp_asph"
      [ -x "$plugin_lmp_asph" ] ||
        echo "install-and-test: $plugin_lmp_asph missing (run the 2025 stage first): the comparison fails" >&2
      # one pytest per file, as CTest runs them (some files share a name)
      for t in $in_lammps_tests; do
        echo "install-and-test: in-lammps: $t"
        (cd "$intree" && env ASPHTRIBO_IN_LAMMPS=1 ASPHTRIBO_LMP_ASPH="$intree/build/lmp" \
           ASPHTRIBO_PLUGIN_LMP_ASPH="$plugin_lmp_asph" ASPHTRIBO_SOURCE="$repo" \
           ASPHTRIBO_LAMMPS_VERSION=20250204 PYTHONPATH="$repo/tools:$repo/unittest" \
           OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
           OMPI_MCA_rmaps_base_oversubscribe=1 \
           /usr/bin/python3 -m pytest -q -rs -p no:cacheprovider "$repo/unittest/$t") || status=1
      done
      ;;
    *) echo "install-and-test: unknown stage '$v' (2021, 2025, in-lammps)" >&2; exit 2;;
  esac
  echo "install-and-test: $v done, $(( $(date +%s) - t0 )) s since the first build"
done
exit $status
