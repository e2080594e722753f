#!/usr/bin/python3
"""Weak-scaling model of pair_style asph on a slab (doc/performance.md), on paper.

    bench/weak_model.py [--ns-per-pair NS] [--local N] [--latency US] [--bandwidth GBS]

Each rank owns a square column a x a of the slab (thickness T, the whole of it: LAMMPS
splits a thin slab in x and y only) with N local particles; the system grows with the
rank count P (weak scaling), so a is fixed. Per step and rank:
  pair time   = N * (pairs per particle) * ns/pair   (each pair once, newton on)
  ghosts      = particles within rc + skin of the column: ((a + 2 rc')^2 - a^2) T / V_cell
  comm bytes  = ghosts * (26 doubles forward: x v vest rho u G S ... + 14 reverse: f drho du L)
  messages    = 4 directions x ceil(rc'/a) swaps, forward and reverse, each a latency
  allreduce   = the CFL dt of fix asph: 2 log2(P) latencies
Pairs per particle in a slab of thickness T < rc: pi (rc^2 T - T^3/6) / (2 V_cell).
"""

import argparse
import math

VCELL = 0.7374 * 0.7374 * 0.7373    # um^3, one CG particle per cell
T = 10 * 0.7373                     # paper slab: 10 layers


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--ns-per-pair", type=float, default=10.0, help="measured pair cost, ns per pair (bench/run.py)")
    ap.add_argument("--local", type=int, default=3000, help="particles per rank (49,000 / 16 ~ 3000)")
    ap.add_argument("--latency", type=float, default=2.0, help="us per message")
    ap.add_argument("--bandwidth", type=float, default=5.0, help="GB/s per rank")
    ap.add_argument("--skin", type=float, default=0.3)
    a = ap.parse_args()
    side = math.sqrt(a.local * VCELL / T)
    print("column side a = %.2f um for %d particles per rank (T = %.2f um)\n" % (side, a.local, T))
    print("| cutoff um | pairs/particle | ghosts/local | comm MB/step/rank | pair s/step | "
          "comm s/step | efficiency P=16 | P=64 | P=256 | P=1024 |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for rc in (8.0, 16.0, 17.2, 68.6):
        rcs = rc + a.skin
        ppp = math.pi * (rc * rc * T - T ** 3 / 6) / (2 * VCELL)
        ghosts = ((side + 2 * rcs) ** 2 - side ** 2) * T / VCELL
        nbytes = ghosts * 40 * 8
        msgs = 2 * 4 * math.ceil(rcs / side)
        tpair = a.local * ppp * a.ns_per_pair * 1e-9
        tcomm = msgs * a.latency * 1e-6 + nbytes / (a.bandwidth * 1e9)
        eff = []
        for P in (16, 64, 256, 1024):
            tred = 2 * math.log2(P) * a.latency * 1e-6
            eff.append(tpair / (tpair + tcomm + tred))
        print("| %g | %.0f | %.1f | %.2f | %.3f | %.2e | %s |" %
              (rc, ppp, ghosts / a.local, nbytes / 1e6, tpair, tcomm,
               " | ".join("%.4f" % e for e in eff)))
    print("\n(ghost memory: ghosts/local x the per-atom arrays; each owned-ghost pair is "
          "computed on one rank only (newton on), so the pair work per rank does not grow "
          "with P)")


if __name__ == "__main__":
    main()
