#!/usr/bin/env bash
# The main job. Fresh Debian 12 machine, as root: install the Debian packages the build
# needs, build ASPH-TRIBO (no tests), run the smooth-contact friction example
# (examples/smooth, default size, G = (0.2, 0.2, 0.1)) in two readings of the paper
# (examples/common/README.md): the default (steady sliding from the loaded
# equilibrium, 10 uN, 20 um) and the preset paper-numbers (the paper read literally
# with K = K_x, at the paper's load per particle, 284 nN on this 256-particle slider,
# 10 um); print the friction coefficient statistics and the energy balance of each
# beside the paper's, and write the friction plots. Then every quantitative figure of
# the paper in its quick mode (tools/asph-figures --quick: Fig. 2a-5d on the small
# systems, 2.5 um each, about 3 minutes on 2 free cores) and print its summary table.
#
# usage: bash tools/main-job.sh [output-dir]      (default: <build-dir>/main-job)
#   env: BUILD=build-dir (default build), NP=MPI ranks (default min(nproc, 4)),
#        EXTRA="-var G33 0.05 ..." (more lmp_asph arguments for the example)
#
# Outputs, all in the output directory:
#   log.smooth          LAMMPS log of the default run (thermo: c_fric[1..3] = F_fri,
#                       F_nor, mu; c_en[1..10] the energy balance)
#   log.paper-numbers   LAMMPS log of the preset run
#   mu-stats.txt        asph-analyze friction and energy statistics of both (also printed)
#   mu-stats.json       the default run's friction statistics as JSON
#   mu-stats-paper-numbers.json   the preset's
#   friction.png, friction-paper-numbers.png   F_fri, F_nor and mu against sliding distance
#   smooth.*.restart    periodic restart files of the default run's sliding stage
#   figures/            asph-figures --quick: fig2a.png ... fig5d.png, fig*.csv (ours
#                       beside the paper's), summary.md and summary.csv (also printed),
#                       runs.csv, the runs' logs in figures/runs/
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
build=${BUILD:-build}
case $build in /*) ;; *) build=$repo/$build ;; esac
out=${1:-$build/main-job}

# --- 1. Debian packages (the same list as tools/install-and-test.sh) ---------------
pkgs="lammps liblammps-dev python3-lammps libopenmpi-dev openmpi-bin libeigen3-dev
      libgtest-dev cmake g++ make python3-numpy python3-pytest python3-matplotlib xz-utils"
missing=$(for p in $pkgs; do dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q "ok installed" || echo "$p"; done)
if [ -n "$missing" ]; then
  echo "main-job: installing" $missing
  if [ "$(id -u)" -ne 0 ]; then echo "main-job: need root to apt-get install" >&2; exit 1; fi
  apt-get update -q
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q $missing
fi

# --- 2. build (lmp_asph and the Python module; no tests, no PLUGIN LAMMPS) ---------
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release \
      -DASPHTRIBO_ENABLE_TESTS=OFF -DASPHTRIBO_PLUGIN_HOST=OFF
cmake --build "$build" -j "$(nproc)"
lmp=$build/lmp_asph
[ -x "$lmp" ] || { echo "main-job: $lmp was not built" >&2; exit 1; }

# --- 3. run examples/smooth at its default size --------------------------------------
np=${NP:-$(nproc)}
[ "$np" -gt 4 ] && np=4
mkdir -p "$out"
out=$(cd "$out" && pwd)
cp examples/smooth/in.smooth examples/smooth/smooth-small.data \
   examples/smooth/smooth-small.groups "$out"/
cd "$out"
rm -f smooth.*.restart
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
common=(-var pot "$repo/potentials/SiO2_alpha.asph" -var common "$repo/examples/common")
echo "main-job: running examples/smooth (reading default) on $np MPI ranks in $out (about 25 s on 2 free cores)"
start=$(date +%s)
mpirun -np "$np" "$lmp" -in in.smooth "${common[@]}" -log log.smooth ${EXTRA:-} > lmp.out
echo "main-job: run finished in $(( $(date +%s) - start )) s (log: $out/log.smooth)"
echo "main-job: running examples/smooth -var reading paper-numbers -var load 284 -var slide 0.2 (about 25 s)"
start=$(date +%s)
mpirun -np "$np" "$lmp" -in in.smooth "${common[@]}" -var reading paper-numbers -var load 284 \
       -var slide 0.2 -var rsteps 0 -log log.paper-numbers ${EXTRA:-} > lmp-paper-numbers.out
echo "main-job: run finished in $(( $(date +%s) - start )) s (log: $out/log.paper-numbers)"

# --- 4. friction statistics and plot -----------------------------------------------
export PYTHONPATH=$build/python:$repo/tools${PYTHONPATH:+:$PYTHONPATH}
py=/usr/bin/python3
{
  echo "== reading default: steady sliding from the loaded equilibrium (10 uN, 20 um)"
  # over whole lattice periods: the stored contact energy swings with them (doc/tools.md)
  $py "$repo/tools/asph-analyze" friction log.smooth --period auto
  $py "$repo/tools/asph-analyze" energy log.smooth --part f_dsl --part f_dsb --period auto
  echo "== reading paper-numbers: literal, K = K_x, the paper's load per particle (284 nN, 10 um)"
  $py "$repo/tools/asph-analyze" friction log.paper-numbers
  $py "$repo/tools/asph-analyze" energy log.paper-numbers --part f_dsl --part f_dsb
  echo "== the paper (smooth, 10 uN): mu mean 0.1376, min 0.1228, max 0.1634, stick/slip 2.0"
} | tee mu-stats.txt
$py "$repo/tools/asph-analyze" friction log.smooth --json > mu-stats.json
$py "$repo/tools/asph-analyze" friction log.paper-numbers --json > mu-stats-paper-numbers.json
$py "$repo/tools/asph-plot" friction log.smooth --label "smooth, 10 uN, reading default" -o friction.png
$py "$repo/tools/asph-plot" friction log.paper-numbers --label "smooth, 284 nN, reading paper-numbers" \
    -o friction-paper-numbers.png
echo "main-job: statistics in $out/mu-stats.txt, plots in $out/friction.png, $out/friction-paper-numbers.png"

# --- 5. every figure of the paper, quick mode (doc/tools.md, asph-figures) ----------
echo "main-job: tools/asph-figures --quick (Fig. 2a-5d, 11 short runs, about 3 min on 2 free cores)"
start=$(date +%s)
$py "$repo/tools/asph-figures" --quick --force -o "$out/figures" --np "$np" --lmp "$lmp"
echo "main-job: figures finished in $(( $(date +%s) - start )) s: $out/figures (summary.md, fig*.png, fig*.csv)"
echo "main-job: doc/results.md says what the readings' numbers mean"
