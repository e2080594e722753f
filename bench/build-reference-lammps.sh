#!/bin/sh
# Build the reference LAMMPS for the benchmarks: the same Debian source the
# package's build fetched, as a shared library, Release. Cached: a second call is a no-op.
#   default: SPH and MACHDYN (which Debian's lmp lacks) and PLUGIN, CMake Release flags
#            (-O3 -DNDEBUG, no -march), in BUILD/bench-lammps
#   native:  SPH and PLUGIN with -O3 -march=native (sph/idealgas at its best on this
#            CPU), in BUILD/bench-lammps-native
# usage: bench/build-reference-lammps.sh BUILD_DIR [default|native]
set -eu
build=$(cd "${1:-build}" && pwd)
flavor=${2:-default}
src="$build/_lammps_source/lammps"
[ -f "$src/cmake/CMakeLists.txt" ] || { echo "no LAMMPS source in $src: configure the package first" >&2; exit 1; }
case "$flavor" in
  default) out="$build/bench-lammps"
           set -- -DPKG_MACHDYN=ON -DDOWNLOAD_EIGEN3=OFF ;;
  native)  out="$build/bench-lammps-native"
           set -- "-DCMAKE_CXX_FLAGS_RELEASE=-O3 -DNDEBUG -march=native" ;;
  *) echo "unknown flavor $flavor (default or native)" >&2; exit 1 ;;
esac
if [ ! -x "$out/lmp" ]; then
  cmake -S "$src/cmake" -B "$out" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON \
        -DPKG_PLUGIN=ON -DPKG_SPH=ON -DBUILD_MPI=ON "$@" \
        -DBUILD_OMP=ON -DWITH_JPEG=OFF -DWITH_PNG=OFF -DWITH_GZIP=OFF -DWITH_FFMPEG=OFF \
        -DBUILD_TOOLS=OFF -DBUILD_DOC=OFF > "$out.configure.log" 2>&1 || { tail -30 "$out.configure.log"; exit 1; }
  cmake --build "$out" --target lmp -j "$(nproc)" > "$out.build.log" 2>&1 || { tail -30 "$out.build.log"; exit 1; }
fi
echo "$out/lmp"
