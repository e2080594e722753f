#!/usr/bin/env bash
# Cross-compile the math layer's unit tests (unittest/math: kernel, tensors, the
# vectorised exp, the pair evaluator and the pair loop itself over its cluster list) for
# aarch64 with Debian's cross compiler and run them under qemu-user: the header-only
# math has no x86-only code. Speed on aarch64 is not measured here (qemu). Debian 12,
# as root (installs the two packages).
#   usage: bash tools/cross-test-aarch64.sh [work-dir [gtest options]]   (default: build/aarch64)
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-build/aarch64}
shift || true
pkgs="g++-aarch64-linux-gnu qemu-user libeigen3-dev libgtest-dev"
missing=$(for p in $pkgs; do dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q "ok installed" || echo "$p"; done)
if [ -n "$missing" ]; then
  echo "cross-test-aarch64: installing $missing"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q $missing
fi
mkdir -p "$work"
cxx="aarch64-linux-gnu-g++ -std=c++17 -O2 -fopenmp-simd -Wall -Wextra"
gt=/usr/src/googletest/googletest
# GoogleTest from Debian's sources (libgtest-dev ships them), for the target
[ -f "$work/gtest-all.o" ] || $cxx -I"$gt/include" -I"$gt" -c "$gt/src/gtest-all.cc" -o "$work/gtest-all.o"
[ -f "$work/gtest_main.o" ] || $cxx -I"$gt/include" -I"$gt" -c "$gt/src/gtest_main.cc" -o "$work/gtest_main.o"
# the pair loop's file with the package's flags for it (-O3 -fno-trapping-math): its
# generic loop, vectorised by the compiler for the target (NEON here)
for f in pair_asph_cluster pair_asph_dispatch; do
  $cxx -O3 -fno-trapping-math -Isrc/ASPH-TRIBO -c src/ASPH-TRIBO/$f.cpp -o "$work/$f.o"
done
$cxx -I"$gt/include" -Isrc/ASPH-TRIBO -I/usr/include/eigen3 \
  unittest/math/test_kernel.cpp unittest/math/test_tensor.cpp unittest/math/test_vexp.cpp \
  unittest/math/test_pair_eval.cpp unittest/math/test_cluster_loop.cpp unittest/math/test_atom_math.cpp \
  "$work/pair_asph_cluster.o" "$work/pair_asph_dispatch.o" \
  "$work/gtest-all.o" "$work/gtest_main.o" -static -pthread -o "$work/test_asph_math"
file "$work/test_asph_math" | sed 's/, BuildID.*//'
qemu-aarch64 "$work/test_asph_math" "$@"
