#!/usr/bin/python3
"""The readings study on the small system (examples/smooth's data): run every line of
readings.txt that has no finished log in logs/ (so it resumes), then tabulate.

    /usr/bin/python3 run.py [--np 1] [--jobs 1] [--lmp ../../build/lmp_asph] [--only NAME ...]
    /usr/bin/python3 run.py --table          # tabulate the logs only: readings.csv, .md

Each run is ../smooth/in.smooth with the line's -var settings and no restart files;
the table has, per reading, the steady-window mu statistics, stick/slip ratio, the
drift of mu over the window, and the energy balance (asph-analyze friction, energy)."""

import argparse
import csv
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(SRC, "tools"))
from asphtribo_tools.analysis import (energy_analysis, friction_analysis,  # noqa: E402
                                      linear_fit, load_series, AnalysisError)
import numpy as np  # noqa: E402


def readings(path=os.path.join(HERE, "readings.txt")):
    out = []
    for line in open(path):
        line = line.split("#", 1)[0].split()
        if not line:
            continue
        name, kv = line[0], line[1:]
        if len(kv) % 2:
            raise SystemExit("readings.txt: %s: odd number of NAME VALUE words" % name)
        out.append((name, list(zip(kv[::2], kv[1::2]))))
    return out


def finished(log):
    return os.path.exists(log) and "Total wall time" in open(log).read()


def run(name, kv, args):
    log = os.path.join(HERE, "logs", "log." + name)
    if finished(log):
        return
    cmd = ([] if args.np == 1 else ["mpirun", "--allow-run-as-root", "-np", str(args.np)])
    cmd += [os.path.abspath(args.lmp), "-in", "in.smooth", "-var", "rsteps", "0",
            "-log", log, "-screen", "none"]
    for k, v in kv:
        cmd += ["-var", k, v]
    t = time.time()
    p = subprocess.run(cmd, cwd=os.path.join(SRC, "examples", "smooth"),
                       env=dict(os.environ, OMP_NUM_THREADS="1"))
    print("%-16s %s  %.0f s" % (name, "ok" if p.returncode == 0 else
                                "FAILED (%d)" % p.returncode, time.time() - t), flush=True)


def summary(name, kv):
    log = os.path.join(HERE, "logs", "log." + name)
    row = {"name": name, "vars": " ".join("%s=%s" % x for x in kv)}
    if not finished(log):
        row["status"] = "missing"
        return row
    s = load_series(log)
    f = friction_analysis(s)
    row.update(status="ok", mu_mean=f["mu"]["mean"], mu_min=f["mu"]["min"],
               mu_max=f["mu"]["max"], fnor_mean=f["fnor"]["mean"],
               ffri_mean=f["ffri"]["mean"], stick_slip=f["stick_slip"]["ratio"])
    # drift: the fitted change of mu over the steady window, relative to its mean
    d = 50.0 * s["Time"]
    d = d - d[0]
    m = d >= f["steady_from_distance"] - 1e-9
    fit = linear_fit(d[m], s["c_fric[3]"][m])
    row["drift"] = fit["slope"] * (d[m].max() - d[m].min())
    try:
        e = energy_analysis(s, parts=("f_dsl", "f_dsb"))
        row.update(W_in=e["delta"]["W_in"], residual=e["relative_residual"],
                   slider_damp=e["parts"]["f_dsl"], substrate_damp=e["parts"]["f_dsb"],
                   Q_visc=e["delta"]["Q_visc"])
    except AnalysisError as err:
        row["energy"] = str(err)
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=1, help="runs at a time (default 1)")
    ap.add_argument("--lmp", default=os.path.join(SRC, "build", "lmp_asph"))
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--table", action="store_true", help="tabulate only")
    a = ap.parse_args()
    os.makedirs(os.path.join(HERE, "logs"), exist_ok=True)
    todo = [r for r in readings() if not a.only or r[0] in a.only]
    if not a.table:
        from concurrent.futures import ThreadPoolExecutor
        with ThreadPoolExecutor(max_workers=a.jobs) as pool:
            list(pool.map(lambda r: run(r[0], r[1], a), todo))
    rows = [summary(n, kv) for n, kv in readings()]
    keys = ["name", "vars", "status", "mu_mean", "mu_min", "mu_max", "drift", "stick_slip",
            "fnor_mean", "ffri_mean", "W_in", "slider_damp", "substrate_damp", "Q_visc",
            "residual"]
    with open(os.path.join(HERE, "readings.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    fmt = lambda v: ("%.4g" % v) if isinstance(v, float) else str(v)  # noqa: E731
    with open(os.path.join(HERE, "readings.md"), "w") as fh:
        fh.write("| " + " | ".join(keys) + " |\n|" + "---|" * len(keys) + "\n")
        for r in rows:
            fh.write("| " + " | ".join(fmt(r.get(k, "")) for k in keys) + " |\n")
    print("wrote readings.csv, readings.md")


if __name__ == "__main__":
    main()
