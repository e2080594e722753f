#!/usr/bin/python3
"""A load sweep of the smooth contact (../smooth) through LAMMPS' Python module.

Each load is one LAMMPS instance in this process, with ASPH-TRIBO's styles registered
by asphtribo.load(lammps()); the run is ../smooth/in.smooth (its data file, the shared
inputs of ../common); the friction statistics of each run's steady window come from
its log (asphtribo_tools.analysis, as asph-analyze friction). Prints, per load, the
mean normal force on the whole slider and the mean F_nor, F_fri and mu of its contact
layer (eq. 20-22) over the steady window, then mu's linear fit against the load.

    /usr/bin/python3 load_sweep.py                           # 142 569 2276 nN, 2 um each
    /usr/bin/python3 load_sweep.py --reading paper-numbers --loads 284 1138 --slide 0.1

Needs the lammps module (Debian's python3-lammps), and asphtribo and asphtribo_tools
on PYTHONPATH: `. build/asphtribo-env.sh` (doc/tools.md).
"""

import argparse
import os
import sys

try:
    from lammps import lammps

    import asphtribo
    from asphtribo_tools import analysis
except ImportError as e:
    sys.exit("load_sweep.py: %s: source build/asphtribo-env.sh first (doc/tools.md)" % e)

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = os.path.dirname(HERE)
SMOOTH = os.path.join(EXAMPLES, "smooth")
POT = os.path.join(os.path.dirname(EXAMPLES), "potentials", "SiO2_alpha.asph")


def run_load(load, reading, slide, log, extra=()):
    """One run of ../smooth/in.smooth at the load `load` (nN, over the slider)."""
    args = ["-log", log, "-screen", "none", "-nocite"]
    for k, v in (("reading", reading), ("load", load), ("slide", slide), ("rsteps", 0),
                 ("data", os.path.join(SMOOTH, "smooth-small")), ("pot", POT),
                 ("common", os.path.join(EXAMPLES, "common"))) + tuple(extra):
        args += ["-var", k, str(v)]
    lmp = asphtribo.load(lammps(cmdargs=args))
    lmp.file(os.path.join(SMOOTH, "in.smooth"))
    lmp.close()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--loads", type=float, nargs="+", default=[142, 569, 2276],
                    help="total normal loads, nN (default: the paper's 5, 20, 80 uN per "
                    "particle of its 9000-particle slider on this 256-particle one)")
    ap.add_argument("--reading", default="default",
                    help="default (default), literal or paper-numbers: ../common/README.md")
    ap.add_argument("--slide", type=float, default=0.04,
                    help="sliding time per load, us (default 0.04 = 2 um at 50 m/s)")
    ap.add_argument("--skip-fraction", type=float, default=0.25,
                    help="transient: this fraction of the sliding distance (default 0.25)")
    ap.add_argument("--logdir", default="load_sweep.logs",
                    help="where the runs' logs go (default load_sweep.logs)")
    ap.add_argument("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"),
                    help="another input variable for every run (e.g. --var every 4)")
    a = ap.parse_args(argv)
    os.makedirs(a.logdir, exist_ok=True)
    print("reading %s, %g um of sliding per load, steady window after the first %g"
          % (a.reading, 50 * a.slide, a.skip_fraction))
    print("%9s %13s %11s %11s %10s %10s %10s" % ("load_nN", "slider_F_nor", "F_nor_nN",
                                                   "F_fri_nN", "mu_mean", "mu_min", "mu_max"))
    loads, mus = [], []
    for load in a.loads:
        log = os.path.join(a.logdir, "log.load_%g.lammps" % load)
        run_load("%g" % load, a.reading, a.slide, log, a.var)
        ser = analysis.load_series(log)
        r = analysis.friction_analysis(ser, ffri="c_fric[1]", fnor="c_fric[2]",
                                       mu="c_fric[3]", distance="f_spr[5]",
                                       skip_fraction=a.skip_fraction)
        # the whole slider's normal force (c_fall[2]) over the same window
        steady = ser["f_spr[5]"] >= r["steady_from_distance"]
        print("%9g %13.6g %11.6g %11.5g %10.4g %10.4g %10.4g" % (
            load, ser["c_fall[2]"][steady].mean(), r["fnor"]["mean"], r["ffri"]["mean"],
            r["mu"]["mean"], r["mu"]["min"], r["mu"]["max"]), flush=True)
        loads.append(load)
        mus.append(r["mu"]["mean"])
    if len(loads) > 1:
        f = analysis.linear_fit(loads, mus)
        print("fit: mu = %.5g + %.5g * load (nN), r^2 = %.3g" % (f["intercept"], f["slope"],
                                                                f["r2"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
