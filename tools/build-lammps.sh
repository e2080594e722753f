#!/usr/bin/env bash
# Build a LAMMPS to build and test ASPH-TRIBO against, from Debian's source package:
# core + PLUGIN, shared library, MPI, Release, with its Python module. Cached: a
# second call with the same DEST and version does nothing.
#   usage: tools/build-lammps.sh DEST [VERSION SUITE]
#   default VERSION SUITE: 20250204+dfsg.1-2 trixie (LAMMPS 4 Feb 2025, Debian 13),
#   fetched on Debian 12 with a private apt configuration (cmake/fetch-lammps-source.sh).
# Products:
#   DEST/source/lammps/        the source tree (headers: -DLAMMPS_SOURCE_DIR)
#   DEST/build/liblammps.so    the library (-DLAMMPS_LIBRARY), DEST/build/lmp (has PLUGIN)
#   DEST/python/lammps/        its Python module, liblammps.so beside it (PYTHONPATH=DEST/python)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
dest=$1
ver=${2:-20250204+dfsg.1-2}
suite=${3:-trixie}
mkdir -p "$dest"
dest=$(cd "$dest" && pwd)
stamp="$dest/.built-$ver"
if [ -f "$stamp" ] && [ -x "$dest/build/lmp" ]; then
  echo "build-lammps: LAMMPS $ver already built in $dest"; exit 0
fi

sh "$here/cmake/fetch-lammps-source.sh" "$dest/source" "$ver" "$suite"
src="$dest/source/lammps"
jobs=${ASPHTRIBO_JOBS:-$(nproc)}
echo "build-lammps: configuring $(sed -n 's/.*LAMMPS_VERSION "\(.*\)".*/\1/p' "$src/src/version.h") in $dest/build"
cmake -S "$src/cmake" -B "$dest/build" -DCMAKE_BUILD_TYPE=Release \
  -DBUILD_SHARED_LIBS=ON -DPKG_PLUGIN=ON -DBUILD_MPI=ON -DBUILD_OMP=OFF \
  -DWITH_JPEG=OFF -DWITH_PNG=OFF -DWITH_GZIP=OFF -DWITH_FFMPEG=OFF -DWITH_CURL=OFF \
  -DBUILD_TOOLS=OFF -DBUILD_DOC=OFF -DLAMMPS_SIZES=smallbig -DDOWNLOAD_POTENTIALS=OFF \
  >"$dest/configure.log" 2>&1 || { tail -40 "$dest/configure.log" >&2; exit 1; }
echo "build-lammps: building liblammps and lmp with $jobs jobs (log: $dest/build.log)"
cmake --build "$dest/build" --target lmp -j "$jobs" >"$dest/build.log" 2>&1 ||
  { tail -40 "$dest/build.log" >&2; exit 1; }

# the Python module finds liblammps.so in its own directory first
rm -rf "$dest/python"
mkdir -p "$dest/python"
cp -r "$src/python/lammps" "$dest/python/lammps"
ln -sf "$dest/build/liblammps.so" "$dest/python/lammps/liblammps.so"
touch "$stamp"
echo "build-lammps: done: $dest/build/lmp, $dest/build/liblammps.so, $dest/python/lammps"
