#!/usr/bin/env python3
"""Time the pair loop alone (asph_loop_bench, bench/loop_bench.cpp) for one or more
builds of it, interleaved, min over the rounds; print each build's time per pass and per
pair and its speed-up against the first build.

  cmake --build BUILD --target asph_loop_bench
  bench/loop_bench.py BUILD/asph_loop_bench [OTHER/asph_loop_bench ...]
      [--cut 8,16] [--precision double,mixed] [--isa avx512,avx2,baseline] [--rounds 5]

To compare a change: build the bench of the old commit in a worktree
(git worktree add /tmp/old REV; cmake -S /tmp/old -B /tmp/old/b ...; cmake --build
/tmp/old/b --target asph_loop_bench) and pass both binaries. Each run is a fresh process
(the loop's ISA is its fourth argument; binaries built before that took it from
$ASPHTRIBO_ISA, which is set too, so that they can still be compared); runs of the same
case follow each other in turn, so that the machine's slow spells hit every build alike.
"""

import argparse
import os
import re
import subprocess
import sys

LINE = re.compile(r"loop (\S+) precision (\S+) cut \S+ um: \d+ atoms, (\d+) pairs, (\d+) of (\d+) "
                  r"passes run \(([0-9.]+)\), lanes of those holding a pair ([0-9.]+)\n"
                  r"time ([0-9.]+) s")


def run(binary, isa, cut, precision, reps):
    env = dict(os.environ, ASPHTRIBO_ISA=isa)
    out = subprocess.run([binary, str(cut), precision, str(reps), isa], capture_output=True,
                         text=True, env=env, check=True).stdout
    m = LINE.search(out)
    if not m:
        sys.exit(f"loop_bench.py: unexpected output of {binary}:\n{out}")
    return dict(isa=m.group(1), pairs=int(m.group(3)), run=int(m.group(4)),
                fill=float(m.group(7)), t=float(m.group(8)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("binaries", nargs="+")
    ap.add_argument("--cut", default="8,16")
    ap.add_argument("--precision", default="double,mixed")
    ap.add_argument("--isa", default="avx512,avx2,baseline")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--reps", type=int, default=2, help="loop calls per run (min taken)")
    a = ap.parse_args()
    print("| loop | precision | cut um | build | lanes of the passes run holding a pair | "
          "s per call | ns per pass run | ns per pair | speed-up vs first |")
    print("|---|---|---|---|---|---|---|---|---|")
    for cut in [float(c) for c in a.cut.split(",")]:
        for prec in a.precision.split(","):
            for isa in a.isa.split(","):
                best = {}
                for _ in range(a.rounds):
                    for b in a.binaries:
                        r = run(b, isa, cut, prec, a.reps)
                        if b not in best or r["t"] < best[b]["t"]:
                            best[b] = r
                t0 = best[a.binaries[0]]["t"]
                for b in a.binaries:
                    r = best[b]
                    # (a binary built before the ISA argument falls back on a CPU without
                    # the ISA: say which loop ran)
                    print(f"| {r['isa']} | {prec} | {cut:g} | {b} | {r['fill']:.3f} | {r['t']:.4f} | "
                          f"{1e9 * r['t'] / r['run']:.2f} | {1e9 * r['t'] / r['pairs']:.3f} | "
                          f"{t0 / r['t']:.3f} |", flush=True)


if __name__ == "__main__":
    main()
