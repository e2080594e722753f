#!/usr/bin/env bash
# Add ASPH-TRIBO to a LAMMPS source tree as a package, to be built into LAMMPS with
# its CMake build like LAMMPS' own packages (doc/in-lammps.md):
#   bash tools/install-into-lammps.sh LAMMPS_TOP
#   cmake -S LAMMPS_TOP/cmake -B build -D PKG_ASPH-TRIBO=on [other packages] ...
# LAMMPS_TOP is the top of the tree (the folder with src/, cmake/ and potentials/).
# It copies src/ASPH-TRIBO to LAMMPS_TOP/src/ASPH-TRIBO, installs the package's
# CMake file as LAMMPS_TOP/cmake/Modules/Packages/ASPH-TRIBO.cmake, copies the
# material files into LAMMPS_TOP/potentials, and adds ASPH-TRIBO to two package
# lists of LAMMPS_TOP/cmake/CMakeLists.txt (STANDARD_PACKAGES, which makes the
# PKG_ASPH-TRIBO option, and the first PKG_WITH_INCL list, which reads the CMake
# file). Running it again copies the files anew (with their times, so that an
# unchanged package is not compiled again) and changes nothing else.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ $# -ne 1 ]; then
  echo "usage: $0 LAMMPS_TOP   (the LAMMPS source tree: the folder with src/ and cmake/)" >&2
  exit 2
fi
top=${1%/}
cml="$top/cmake/CMakeLists.txt"
for f in "$top/src/version.h" "$cml" "$top/cmake/Modules/Packages"; do
  if [ ! -e "$f" ]; then
    echo "install-into-lammps: '$top' is not a LAMMPS source tree: no $f" >&2
    exit 1
  fi
done
version=$(sed -n 's/.*LAMMPS_VERSION "\(.*\)".*/\1/p' "$top/src/version.h")
grep -q '^set(STANDARD_PACKAGES' "$cml" && grep -q '^foreach(PKG_WITH_INCL ' "$cml" || {
  echo "install-into-lammps: $cml (LAMMPS $version) has no set(STANDARD_PACKAGES or foreach(PKG_WITH_INCL line to add the package to" >&2
  exit 1
}
if [ -e "$top/src/pair_asph.cpp" ] || [ -e "$top/src/atom_vec_asph.h" ]; then
  echo "install-into-lammps: $top/src has ASPH-TRIBO files of LAMMPS' make build (make no-asph-tribo); remove them first" >&2
  exit 1
fi

# the package's files: only what is in src/ASPH-TRIBO now
rm -rf "$top/src/ASPH-TRIBO"
mkdir -p "$top/src/ASPH-TRIBO"
cp -p "$here"/src/ASPH-TRIBO/*.cpp "$here"/src/ASPH-TRIBO/*.h "$top/src/ASPH-TRIBO/"
cp -p "$here/cmake/in-lammps/ASPH-TRIBO.cmake" "$top/cmake/Modules/Packages/ASPH-TRIBO.cmake"
mkdir -p "$top/potentials"
for f in "$here"/potentials/*.asph; do cp -p "$f" "$top/potentials/"; done

# the two lists, each edited once
if ! grep -q '^  ASPH-TRIBO$' "$cml"; then
  sed -i 's/^set(STANDARD_PACKAGES$/&\n  ASPH-TRIBO/' "$cml"
fi
if ! grep -q '^foreach(PKG_WITH_INCL ASPH-TRIBO ' "$cml"; then
  sed -i '0,/^foreach(PKG_WITH_INCL /s//foreach(PKG_WITH_INCL ASPH-TRIBO /' "$cml"
fi
grep -q '^  ASPH-TRIBO$' "$cml" && grep -q '^foreach(PKG_WITH_INCL ASPH-TRIBO ' "$cml" || {
  echo "install-into-lammps: could not add ASPH-TRIBO to the package lists of $cml" >&2
  exit 1
}
echo "install-into-lammps: ASPH-TRIBO added to LAMMPS $version in $top"
echo "install-into-lammps: now  cmake -S $top/cmake -B BUILD -D PKG_ASPH-TRIBO=on ..."
