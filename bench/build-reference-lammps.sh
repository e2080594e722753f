#!/bin/sh
# Build the reference LAMMPS for the benchmarks: the same Debian source the
# package's build fetched, with the SPH and MACHDYN packages (which Debian's lmp
# lacks) and PLUGIN, as a shared library, Release. Cached: a second call is a no-op.
# usage: bench/build-reference-lammps.sh BUILD_DIR      (the package's CMake build dir)
set -eu
build=$(cd "${1:-build}" && pwd)
src="$build/_lammps_source/lammps"
out="$build/bench-lammps"
[ -f "$src/cmake/CMakeLists.txt" ] || { echo "no LAMMPS source in $src: configure the package first" >&2; exit 1; }
if [ ! -x "$out/lmp" ]; then
  cmake -S "$src/cmake" -B "$out" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON \
        -DPKG_PLUGIN=ON -DPKG_SPH=ON -DPKG_MACHDYN=ON -DDOWNLOAD_EIGEN3=OFF -DBUILD_MPI=ON \
        -DBUILD_OMP=ON -DWITH_JPEG=OFF -DWITH_PNG=OFF -DWITH_GZIP=OFF -DWITH_FFMPEG=OFF \
        -DBUILD_TOOLS=OFF -DBUILD_DOC=OFF > "$out.configure.log" 2>&1 || { tail -30 "$out.configure.log"; exit 1; }
  cmake --build "$out" --target lmp -j "$(nproc)" > "$out.build.log" 2>&1 || { tail -30 "$out.build.log"; exit 1; }
fi
echo "$out/lmp"
