#!/usr/bin/env python3
"""Cost of pair_style asph's kernel-reach check (doc/pair_asph.md, Cutoff) against a step.

  bench/reach_bench.py BUILD [--atoms 100000]

1. compiles bench/reach_bench.cpp (the check's loop over the owned atoms, the math
   layer alone) with the package's flags and times it per atom;
2. runs BUILD/lmp_asph on a periodic block of the README's material and kernel
   (G = 0.5/um on the 0.7374 um lattice, cutoff 7 um, 1152 atoms), re-neighbouring
   every step, and takes its time per atom and step from LAMMPS' loop time;
3. prints the check's share of a step when it runs every step (the worst case: it
   runs at each re-neighbouring).
Timings on a shared machine are noisy: run it on an idle one, or read the ratio as an
order of magnitude."""

import argparse
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.join(os.path.dirname(HERE), "src", "ASPH-TRIBO")

BLOCK = """units micro
atom_style asph
atom_modify map array
boundary p p p
comm_modify vel yes
lattice custom 1.0 a1 0.7374 0 0 a2 0 0.7374 0 a3 0 0 0.7373 basis 0 0 0
region box block 0 12 0 12 0 8
create_box 1 box
create_atoms 1 box
mass 1 1.061
asph_shape all 0.5 0.5 0.5 0 0 0 rho 2.648 u 0
pair_style asph file {pot}
pair_coeff 1 1 7.0
velocity all create 300 4928 loop geom
neigh_modify every 1 delay 0 check no
fix int all asph cfl 0.3
run {steps}
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("build")
    ap.add_argument("--atoms", type=int, default=100000)
    ap.add_argument("--steps", type=int, default=20)
    a = ap.parse_args()
    a.build = os.path.abspath(a.build)
    tmp = tempfile.mkdtemp(prefix="reach-bench-")
    exe = os.path.join(tmp, "reach_bench")
    subprocess.run(["g++", "-O3", "-DNDEBUG", "-march=native", "-I", SRC,
                    "-I", "/usr/include/eigen3", os.path.join(HERE, "reach_bench.cpp"), "-o",
                    exe], check=True)
    out = subprocess.run([exe, str(a.atoms), "20"], capture_output=True, text=True,
                         check=True).stdout
    print(out.strip())
    check_ns = float(re.search(r"([0-9.]+) ns per atom \(past", out).group(1))

    pot = os.path.join(os.path.dirname(HERE), "potentials", "SiO2_alpha.asph")
    with open(os.path.join(tmp, "in.block"), "w") as f:
        f.write(BLOCK.format(pot=pot, steps=a.steps))
    p = subprocess.run([os.path.join(a.build, "lmp_asph"), "-in", "in.block", "-log", "none"],
                       cwd=tmp, capture_output=True, text=True)
    if p.returncode:
        sys.exit(p.stdout[-2000:] + p.stderr[-2000:])
    m = re.search(r"Loop time of ([0-9.e+-]+) on \d+ procs for (\d+) steps with (\d+) atoms",
                  p.stdout)
    t, steps, natoms = float(m.group(1)), int(m.group(2)), int(m.group(3))
    step_ns = 1e9 * t / (steps * natoms)
    print(f"LAMMPS step: {natoms} atoms, {step_ns:.0f} ns per atom and step "
          f"(re-neighbouring every step)")
    print(f"reach check at every step: {100 * check_ns / step_ns:.3f} % of a step")


if __name__ == "__main__":
    main()
