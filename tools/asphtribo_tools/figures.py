"""Every quantitative figure of the paper by one command: the small-system runs of
``examples/``, and for each figure a PNG and a CSV table of ours beside the paper's
numbers, plus one summary table (``asph-figures``; doc/tools.md).

Runs (reading ``paper-numbers`` of examples/common, the reading that reproduces the
paper's smooth contact; each run is one ``lmp_asph -in examples/<ex>/in.<ex>`` in
``DIR/runs`` with the example's data file, no restart files):

* smooth contact (``examples/smooth``, 256 on 576 particles) at the paper's load per
  particle (284 nN on 256 = 10 uN on the paper's 9000): the shapes G33 = 0.1 and 0.05
  with the mean G_ij columns (``gmean yes``) give Fig. 2a, 2b, 3a and 4b; the loads
  142-2276 nN (the paper's 5-80 uN per particle) Fig. 3b, its 284 nN point being the
  G33 = 0.1 run; the six orientations of G33 = 0.05 Fig. 4a;
* sinusoidal contacts (``examples/sinusoidal``, its shipped data files, the example's
  load) with the contact layer as the band the interface spans (``layer band``) and
  G33 = 0.05 (the paper's Fig. 5 shape): N_am = 3 at several N_wl (Fig. 5c); N_am = 0..
  at N_wl = 40, the paper's wavelength, on the 8 x 40 footprint in ``precision mixed``
  (Fig. 5d, full mode), or at N_wl = 12 sharing 5c's N_am = 3 run (quick mode). Without
  the ``layer`` switch in examples/common/settings.in they are reported as not
  available.

A run whose complete log (``Total wall time``) is already in ``DIR/runs`` is reused,
not run again (``--force`` runs it anyway); log names carry every parameter, so a
quick and a full run never share a log. Statistics are those of ``asph-analyze
friction`` (steady window: the last 80 % of the sliding distance).

"Within 10 %": |ours - paper| <= 0.1 |paper|; where the paper says curves coincide or
change very little (paper value 0), ours (a relative difference) <= 0.1. The rows that
miss the paper's number carry a note saying where doc/results.md explains why
(MISSES). Every mu axis starts at 0, as the paper's do.
"""

import csv
import math
import os
import shlex
import shutil
import subprocess
import sys
import time

import numpy as np

from . import add_version
from . import analysis
from .common import child_env, first_error, fmt_g, fmt_short, pyplot, save_png

# the paper's numbers (its text; 5d's slope from its N_am = 3 mean and intercept)
PAPER = {
    "stick_slip": 2.0,
    "mu_mean": 0.1376, "mu_min": 0.1228, "mu_max": 0.1634,
    "mu_5uN": 0.1379, "mu_80uN": 0.1341,
    "sin3_mean": 0.579, "sin3_max": 0.689,
    "sin_intercept": 0.163, "sin_slope": (0.579 - 0.163) / 3,
}
# the paper's loads (uN, on 9000 slider particles) and ours at the same load per
# particle on the 256-particle slider of examples/smooth (nN; examples/load)
LOADS = [(5, 142), (10, 284), (20, 569), (40, 1138), (80, 2276)]
ORIENTATIONS = [(0, 0, -30), (0, 0, 30), (0, 0, -60), (0, 0, 60), (-45, -45, -45),
                (45, 45, 45)]
FIGURES = ["2a", "2b", "3a", "3b", "4a", "4b", "5c", "5d"]
MODES = {
    # sliding time (us) of the smooth and sinusoidal runs, and the cases; Fig. 5d's
    # series: its wavelength, sliding time and pair precision (None: the example's)
    "quick": {"slide": 0.05, "slide_sin": 0.05, "loads": [142, 284, 2276],
              "orientations": [(0, 0, 30), (0, 0, -60), (45, 45, 45)],
              "n_wl": [6, 12], "n_am": [0, 1, 3], "wl_5d": 12, "slide_5d": 0.05,
              "precision_5d": None},
    "full": {"slide": 0.2, "slide_sin": 0.1, "loads": [l for _, l in LOADS],
             "orientations": ORIENTATIONS, "n_wl": [4, 6, 8, 12, 24],
             "n_am": [0, 1, 2, 3, 5, 7, 9], "wl_5d": 40, "slide_5d": 0.06,
             "precision_5d": "mixed"},
}
# the summary rows that miss the paper's number: (figure, start of the quantity), and
# the note that says where doc/results.md explains why
WHY = "why: doc/results.md, The three figures that miss"
MISSES = {("2a", "stick time / slip time"): WHY,
          ("3b", "change of mean mu 5 -> 80 uN"): WHY,
          ("5d", "mean mu against N_am"): WHY}
LOAD = 284               # the paper's 10 uN per particle on examples/smooth
GCOLS = ["c_gm[1]", "c_gm[4]", "c_gm[6]", "c_gm[2]", "c_gm[3]", "c_gm[5]"]
GNAMES = ["G11", "G22", "G33", "G12", "G13", "G23"]


class FiguresError(RuntimeError):
    pass


# ---------------------------------------------------------------------------- cases

class Case:
    """One LAMMPS run: an example's input with -var settings."""

    def __init__(self, name, example, data, var):
        self.name, self.example, self.data, self.var = name, example, data, var
        self.log = None           # path once run (or reused)
        self.status = "not run"   # ok | reused | failed | not available
        self.error = ""
        self.wall = 0.0

    @property
    def ok(self):
        return self.status in ("ok", "reused")


def smooth_case(slide, G33=0.1, load=LOAD, orient=(0, 0, 0), gmean=False):
    o = "" if orient == (0, 0, 0) else "-o%d_%d_%d" % orient
    name = "smooth-G%g-%dnN%s-s%g" % (G33, load, o, slide)
    var = {"reading": "paper-numbers", "load": load, "G33": G33, "slide": slide,
           "phi": orient[0], "psi": orient[1], "theta": orient[2], "rsteps": 0}
    if gmean:
        var["gmean"] = "yes"
        name += "-g"
    return Case(name, "smooth", "smooth-small", var)


def sin_case(slide, n_am, n_wl, precision=None):
    name = "sin-am%d-wl%d-band-s%g" % (n_am, n_wl, slide)
    var = {"reading": "paper-numbers", "layer": "band", "N_am": n_am, "N_wl": n_wl,
           "G33": 0.05, "slide": slide, "rsteps": 0}
    if precision:
        var["precision"] = precision
        name += "-" + precision
    return Case(name, "sinusoidal", "sinusoidal-am%d-wl%d" % (n_am, n_wl), var)


def plan(mode, figures, examples):
    """{figure: [cases]} for the figures asked, cases shared between figures."""
    m = MODES[mode]
    shared = {}

    def get(c):
        return shared.setdefault(c.name, c)

    s = m["slide"]
    shapes = [get(smooth_case(s, 0.1, gmean=True)), get(smooth_case(s, 0.05, gmean=True))]
    out = {"2a": shapes, "2b": shapes, "3a": shapes, "4b": shapes}
    out["3b"] = [shapes[0] if l == LOAD else get(smooth_case(s, 0.1, l))
                 for l in m["loads"]]
    out["4a"] = [get(smooth_case(s, 0.05, orient=o)) for o in m["orientations"]]
    ss = m["slide_sin"]
    sdir = os.path.join(examples, "sinusoidal")
    have = lambda a, w: os.path.exists(os.path.join(sdir, "sinusoidal-am%d-wl%d.data"
                                                    % (a, w)))
    out["5c"] = [get(sin_case(ss, 3, w)) for w in m["n_wl"] if have(3, w)]
    w = m["wl_5d"]
    out["5d"] = [get(sin_case(m["slide_5d"], a, w, m["precision_5d"]))
                 for a in m["n_am"] if have(a, w)]
    return {f: out[f] for f in figures}


def layer_switch(examples):
    """True if examples/common has the contact-layer switch (variable layer)."""
    try:
        with open(os.path.join(examples, "common", "settings.in")) as f:
            return any(line.split()[:2] == ["variable", "layer"] for line in f)
    except OSError:
        return False


# ---------------------------------------------------------------------------- running

def find_lmp(given=None):
    if given:
        return given
    if os.environ.get("ASPHTRIBO_LMP_ASPH"):
        return os.environ["ASPHTRIBO_LMP_ASPH"]
    try:
        from asphtribo import _config
        if os.path.exists(_config.LMP_ASPH):
            return _config.LMP_ASPH
    except (ImportError, AttributeError):
        pass
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    b = os.path.join(os.path.dirname(here), "build", "lmp_asph")
    return b if os.path.exists(b) else (shutil.which("lmp_asph") or "lmp_asph")


def find_examples(given=None):
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    cands = [given] if given else [
        os.path.join(os.path.dirname(here), "examples"),           # source tree
        os.path.join(sys.prefix, "share", "asphtribo", "examples"),
        os.path.normpath(os.path.join(here, "..", "..", "..", "share", "asphtribo",
                                      "examples"))]                # installed
    for c in cands:
        if c and os.path.exists(os.path.join(c, "common", "in.slide")):
            return os.path.abspath(c)
    raise FiguresError("no examples folder (with common/in.slide) in %s; give --examples"
                       % ", ".join(c for c in cands if c))


def find_pot(given, examples):
    if given:
        return os.path.abspath(given)
    c = os.path.normpath(os.path.join(examples, "..", "potentials", "SiO2_alpha.asph"))
    if not os.path.exists(c):
        try:
            from asphtribo import _config
            c = os.path.join(_config.POTENTIALS, "SiO2_alpha.asph")
        except (ImportError, AttributeError):
            pass
    return c


def complete(log):
    try:
        with open(log, errors="replace") as f:
            return "Total wall time" in f.read()
    except OSError:
        return False


def command(case, ctx):
    ex = ctx["examples"]
    cmd = list(ctx["launcher"]) + [ctx["lmp"], "-in",
                                    os.path.join(ex, case.example, "in." + case.example)]
    var = dict(case.var, data=os.path.join(ex, case.example, case.data),
               pot=ctx["pot"], common=os.path.join(ex, "common"))
    for k, v in var.items():
        cmd += ["-var", k, str(v)]
    return cmd + ["-log", "log." + case.name, "-screen", "none"]


def run_case(case, ctx, say):
    rundir = ctx["rundir"]
    log = os.path.join(rundir, "log." + case.name)
    if complete(log) and not ctx["force"]:
        case.log, case.status = log, "reused"
        say("  %-40s reused %s" % (case.name, os.path.relpath(log, ctx["out"])))
        return
    cmd = command(case, ctx)
    t0 = time.time()
    with open(os.path.join(rundir, "out." + case.name), "w") as out:
        out.write(" ".join(shlex.quote(c) for c in cmd) + "\n")
        out.flush()
        try:
            p = subprocess.run(cmd, cwd=rundir, stdout=out, stderr=subprocess.STDOUT,
                               env=child_env(ranks=ctx["np"]), timeout=ctx["timeout"])
            rc = p.returncode
        except subprocess.TimeoutExpired:
            rc = "timeout"
        except OSError as e:
            rc = str(e)
    case.wall = time.time() - t0
    case.log = log
    if rc == 0 and complete(log):
        case.status = "ok"
    else:
        case.status = "failed"
        case.error = first_error(log, os.path.join(rundir, "out." + case.name))[:160] or \
            "exit %s" % rc
    say("  %-40s %s in %.0f s%s" % (case.name, case.status, case.wall,
                                     (": " + case.error) if case.error else ""))


# ---------------------------------------------------------------------------- numbers

def series(case):
    return analysis.load_series(case.log)


def fstats(case):
    if not hasattr(case, "_stats"):
        case._stats = analysis.friction_analysis(series(case))
    return case._stats


def coincidence(cases, col):
    """Largest difference of `col` between any two runs, row by row over the common
    rows, relative to the first run's steady mean |col|."""
    arrs = [series(c)[col] for c in cases]
    n = min(len(a) for a in arrs)
    if n == 0 or len(arrs) < 2:
        return math.nan
    A = np.array([a[:n] for a in arrs])
    scale = abs(fstats(cases[0])[{"c_fric[1]": "ffri", "c_fric[2]": "fnor",
                                  "c_fric[3]": "mu"}[col]]["mean"])
    return float((A.max(axis=0) - A.min(axis=0)).max() / scale) if scale > 0 else math.nan


def within(ours, paper):
    if ours is None or paper is None or not np.isfinite(ours):
        return "-"
    if paper == 0:
        return "yes" if abs(ours) <= 0.1 else "no"
    return "yes" if abs(ours - paper) <= 0.1 * abs(paper) else "no"


class Row:
    def __init__(self, fig, quantity, paper, ours, note=""):
        self.fig, self.quantity, self.paper, self.ours, self.note = (fig, quantity, paper,
                                                                     ours, note)

    def cells(self):
        num = isinstance(self.ours, (int, float)) and not isinstance(self.ours, bool)
        paper = self.paper if isinstance(self.paper, str) else fmt_short(self.paper)
        ours = fmt_short(self.ours) if num else str(self.ours)
        w = within(self.ours, self.paper if not isinstance(self.paper, str) else
                   (0.0 if self.paper.startswith(("0 ", "0(")) else None)) if num else "-"
        note = self.note or next((v for (f, q), v in MISSES.items()
                                  if f == self.fig and self.quantity.startswith(q)), "")
        return [self.fig, self.quantity, paper, ours, w, note]


# ---------------------------------------------------------------------------- figures

def _save(fig, path):
    fig.tight_layout()
    save_png(fig, path, dpi=100)


def _paper_cell(p):
    return p if isinstance(p, str) else fmt_short(p)


def _mu_from_zero(ax):
    """A mu axis from 0, as the paper's (the top as plotted)."""
    ax.set_ylim(0, ax.get_ylim()[1])


def _write_table(path, rows):
    """A figure's table: case, quantity, ours, paper (numbers to 6 digits)."""
    def cell(v):
        return v if isinstance(v, str) else fmt_g(v, none="-")
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "quantity", "ours", "paper"])
        for r in rows:
            w.writerow([r[0], r[1], cell(r[2]), cell(r[3])])


def _dist(ser):
    return ser["f_spr[5]"]


def _label(case):
    v = case.var
    if case.example == "sinusoidal":
        return "N_am = %s, N_wl = %s" % (v["N_am"], v["N_wl"])
    if (v["phi"], v["psi"], v["theta"]) != (0, 0, 0):
        return "(%g, %g, %g)" % (v["phi"], v["psi"], v["theta"])
    return "G33 = %g, %g nN" % (v["G33"], v["load"])


def fig_2(letter, cases, out):
    col, what, unit = {"a": ("c_fric[1]", "friction force", "ffri"),
                       "b": ("c_fric[2]", "normal force", "fnor")}[letter]
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 6))
    table = []
    for n, c in enumerate(cases):
        s = series(c)
        ax.plot(_dist(s), s[col], ["-", "--"][n % 2], lw=1.2, label=_label(c))
        st = fstats(c)[unit]
        table += [[_label(c), "%s mean (nN)" % what, st["mean"], "-"],
                  [_label(c), "%s min (nN)" % what, st["min"], "-"],
                  [_label(c), "%s max (nN)" % what, st["max"], "-"]]
        if letter == "a":
            table.append([_label(c), "stick time / slip time",
                          fstats(c)["stick_slip"]["ratio"], PAPER["stick_slip"]])
    d = coincidence(cases, col)
    table.append(["both", "largest difference / mean", d, "0 (coincide)"])
    ax.set_xlabel("sliding distance (um)")
    ax.set_ylabel("%s over the contact layer (nN)" % what)
    ax.set_title("Fig. 2%s: %s, the two shapes (paper: the curves coincide)" % (letter,
                                                                               what))
    ax.grid(alpha=0.3)
    ax.legend()
    _save(fig, os.path.join(out, "fig2%s.png" % letter))
    _write_table(os.path.join(out, "fig2%s.csv" % letter), table)
    rows = [Row("2" + letter, "%s: G33 = 0.05 vs 0.1, largest difference / mean" % what,
                "0 (coincide)", d)]
    if letter == "a":
        rows.insert(0, Row("2a", "stick time / slip time (G33 = 0.1)", PAPER["stick_slip"],
                           fstats(cases[0])["stick_slip"]["ratio"]))
    return rows


def _band(ax, paper=True):
    if paper:
        for k, ls in (("mu_mean", "-"), ("mu_min", ":"), ("mu_max", ":")):
            ax.axhline(PAPER[k], color="k", ls=ls, lw=1,
                       label="paper %s %.4g" % (k[3:], PAPER[k]))


def fig_mu_curves(name, cases, out, title):
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 6))
    table = []
    for n, c in enumerate(cases):
        s = series(c)
        st = fstats(c)
        ax.plot(_dist(s), s["c_fric[3]"], ["-", "--", "-.", ":"][n % 4], lw=1.2,
                label="%s (mean %.4g)" % (_label(c), st["mu"]["mean"]))
        for k in ("mean", "min", "max"):
            table.append([_label(c), "mu %s" % k, st["mu"][k], PAPER["mu_" + k]])
    _band(ax)
    ax.axvspan(0, fstats(cases[0])["steady_from_distance"], color="0.9", zorder=0,
               label="transient (not in the statistics)")
    ax.set_xlabel("sliding distance (um)")
    ax.set_ylabel("friction coefficient")
    ax.set_ylim(0, 0.25)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small", ncol=2)
    _save(fig, os.path.join(out, name + ".png"))
    return table


def fig_3a(cases, out):
    table = fig_mu_curves("fig3a", cases, out, "Fig. 3a: mu against distance, the two "
                          "shapes, the paper's band")
    _write_table(os.path.join(out, "fig3a.csv"), table)
    m = fstats(cases[0])["mu"]
    return [Row("3a", "mu %s (G33 = 0.1)" % k, PAPER["mu_" + k], m[k])
            for k in ("mean", "min", "max")]


def fig_3b(cases, out):
    paper_load = {l: u for u, l in LOADS}
    x = np.array([paper_load[c.var["load"]] for c in cases], float)
    y = np.array([fstats(c)["mu"]["mean"] for c in cases])
    table = [["%d nN (paper %g uN)" % (c.var["load"], u), "mean mu", v,
              {5: PAPER["mu_5uN"], 80: PAPER["mu_80uN"]}.get(u, "-")]
             for c, u, v in zip(cases, x, y)]
    fit = analysis.linear_fit(x, y) if len(x) >= 2 else None
    pslope = (PAPER["mu_80uN"] - PAPER["mu_5uN"]) / 75
    if fit:
        table += [["fit", "slope (1/uN)", fit["slope"], pslope],
                  ["fit", "intercept", fit["intercept"], PAPER["mu_5uN"] - 5 * pslope],
                  ["fit", "r^2", fit["r2"], "linear"]]
    _write_table(os.path.join(out, "fig3b.csv"), table)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 6))
    ax.plot(x, y, "o", ms=7, label="ours (load per particle of the paper's load)")
    if fit:
        xx = np.linspace(5, 80, 20)
        ax.plot(xx, fit["slope"] * xx + fit["intercept"], "-", lw=1.2,
                label="fit %.3g x + %.4g" % (fit["slope"], fit["intercept"]))
    ax.plot([5, 80], [PAPER["mu_5uN"], PAPER["mu_80uN"]], "k--", lw=1,
            label="paper 0.1379 -> 0.1341")
    ax.set_xlabel("the paper's load (uN, on 9000 particles)")
    ax.set_ylabel("mean friction coefficient")
    _mu_from_zero(ax)
    ax.set_title("Fig. 3b: mean mu against load")
    ax.grid(alpha=0.3)
    ax.legend()
    _save(fig, os.path.join(out, "fig3b.png"))
    at = dict(zip(x.tolist(), y.tolist()))
    rows = [Row("3b", "mean mu at 5 uN (142 nN)", PAPER["mu_5uN"], at.get(5.0, "not run")),
            Row("3b", "mean mu at 80 uN (2276 nN)", PAPER["mu_80uN"],
                at.get(80.0, "not run"))]
    if 5.0 in at and 80.0 in at:
        rows.append(Row("3b", "change of mean mu 5 -> 80 uN",
                        PAPER["mu_80uN"] - PAPER["mu_5uN"], at[80.0] - at[5.0]))
    return rows


def fig_4a(cases, out):
    table = fig_mu_curves("fig4a", cases, out, "Fig. 4a: mu against distance, G = (0.2, "
                          "0.2, 0.05) turned (paper: the curves coincide)")
    for r in table:
        r[3] = "-"          # the paper gives no numbers for these curves
    d = coincidence(cases, "c_fric[3]")
    table.append(["all", "largest difference of mu / mean", d, "0 (coincide)"])
    _write_table(os.path.join(out, "fig4a.csv"), table)
    means = [fstats(c)["mu"]["mean"] for c in cases]
    return [Row("4a", "mu of %d orientations: largest difference / mean" % len(cases),
                "0 (coincide)", d),
            Row("4a", "mean mu over the orientations (the paper: no number)", "-",
                float(np.mean(means)))]


def fig_4b(cases, out):
    plt = pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    table, worst = [], 0.0
    for n, c in enumerate(cases):
        s = series(c)
        t = s["Time"]
        for k, (col, g) in enumerate(zip(GCOLS, GNAMES)):
            v = s[col]
            ch = float(np.abs(v - v[0]).max())
            worst = max(worst, ch)
            table.append([_label(c), "mean %s at t = 0 (1/um)" % g, float(v[0]), "-"])
            table.append([_label(c), "largest change of mean %s (1/um)" % g, ch,
                          "very little"])
            ax = axes[0 if k < 3 else 1]
            ax.plot(t, v - v[0], ["-", "--"][n % 2], lw=1.2,
                    label="%s, %s" % (g, _label(c).split(",")[0]))
    for ax, what in zip(axes, ("i = j", "i != j")):
        ax.set_ylabel("mean G_ij - G_ij(0), %s (1/um)" % what)
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small", ncol=3)
    axes[0].set_title("Fig. 4b: mean G_ij against time (paper: changes very little)")
    axes[1].set_xlabel("time (us)")
    _save(fig, os.path.join(out, "fig4b.png"))
    rel = worst / float(series(cases[0])["c_gm[1]"][0])
    table.append(["both", "largest change of a mean G_ij / G11", rel, "0 (very little)"])
    _write_table(os.path.join(out, "fig4b.csv"), table)
    return [Row("4b", "largest change of a mean G_ij over the run / G11", "0 (very little)",
                rel)]


def _sin_stats(cases):
    return [(c.var["N_am"], c.var["N_wl"], fstats(c)["mu"]) for c in cases]


def fig_5c(cases, out):
    st = _sin_stats(cases)
    wl = np.array([w for _, w, _ in st], float)
    mean = np.array([m["mean"] for _, _, m in st])
    mx = np.array([m["max"] for _, _, m in st])
    table = [["N_am = 3, N_wl = %d" % w, "mu %s" % k, m[k],
              {"mean": PAPER["sin3_mean"], "max": PAPER["sin3_max"]}.get(k, "-")]
             for _, w, m in st for k in ("mean", "min", "max")]
    spread = float((mean.max() - mean.min()) / mean.mean())
    table.append(["all", "(max - min) / mean of the mean mu over N_wl", spread,
                  "0 (nearly independent)"])
    _write_table(os.path.join(out, "fig5c.csv"), table)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 6))
    ax.plot(wl, mean, "o-", label="ours, mean mu")
    ax.plot(wl, mx, "s--", label="ours, max mu")
    ax.axhline(PAPER["sin3_mean"], color="k", lw=1, label="paper mean 0.579")
    ax.axhline(PAPER["sin3_max"], color="k", ls=":", lw=1, label="paper max 0.689")
    ax.set_xlabel("N_wl (wavelength / |l_b|)")
    ax.set_ylabel("friction coefficient")
    _mu_from_zero(ax)
    ax.set_title("Fig. 5c: mu against the wavelength, N_am = 3 (layer band)")
    ax.grid(alpha=0.3)
    ax.legend()
    _save(fig, os.path.join(out, "fig5c.png"))
    return [Row("5c", "N_am = 3: mean mu over N_wl = %s" % ", ".join("%d" % w for w in wl),
                PAPER["sin3_mean"], float(mean.mean())),
            Row("5c", "N_am = 3: largest max mu", PAPER["sin3_max"], float(mx.max())),
            Row("5c", "N_am = 3: (max - min) / mean of the mean mu over N_wl",
                "0 (nearly independent)", spread)]


def fig_5d(cases, out):
    st = _sin_stats(cases)
    wl = ", ".join(sorted({"%d" % w for _, w, _ in st}))
    am = np.array([a for a, _, _ in st], float)
    mean = np.array([m["mean"] for _, _, m in st])
    table = [["N_am = %d, N_wl = %d" % (a, w), "mu %s" % k, m[k], "-"]
             for a, w, m in st for k in ("mean", "min", "max")]
    fit = analysis.linear_fit(am, mean) if len(am) >= 2 else None
    if fit:
        table += [["fit", "slope", fit["slope"], PAPER["sin_slope"]],
                  ["fit", "intercept (N_am -> 0)", fit["intercept"], PAPER["sin_intercept"]],
                  ["fit", "r^2", fit["r2"], "linear"]]
    _write_table(os.path.join(out, "fig5d.csv"), table)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 6))
    ax.plot(am, mean, "o", ms=7, label="ours, mean mu (N_wl = %s)" % wl)
    xx = np.linspace(0, max(4, am.max()), 20)
    if fit:
        ax.plot(xx, fit["slope"] * xx + fit["intercept"], "-", lw=1.2,
                label="fit %.4g N_am + %.4g (r$^2$ = %.3f)" % (fit["slope"],
                                                              fit["intercept"], fit["r2"]))
    ax.plot(xx, PAPER["sin_slope"] * xx + PAPER["sin_intercept"], "k--", lw=1,
            label="paper 0.163 + 0.139 N_am (N_wl = 40)")
    ax.set_xlabel("N_am (amplitude / |l_c|)")
    ax.set_ylabel("mean friction coefficient")
    _mu_from_zero(ax)
    ax.set_title("Fig. 5d: mean mu against the amplitude, N_wl = %s (layer band)" % wl)
    ax.grid(alpha=0.3)
    ax.legend()
    _save(fig, os.path.join(out, "fig5d.png"))
    if not fit:
        return [Row("5d", "fit of mean mu against N_am", "linear", "fewer than 2 runs")]
    return [Row("5d", "mean mu against N_am (N_wl = %s): intercept" % wl,
                PAPER["sin_intercept"], fit["intercept"]),
            Row("5d", "slope per N_am (paper: (0.579 - 0.163)/3)", PAPER["sin_slope"],
                fit["slope"]),
            Row("5d", "r^2 of the linear fit", 1.0, fit["r2"])]


# quantities of each figure's summary rows when it cannot be made
PLACEHOLDER = {
    "2a": [("stick time / slip time (G33 = 0.1)", PAPER["stick_slip"]),
           ("friction force: G33 = 0.05 vs 0.1, largest difference / mean", "0 (coincide)")],
    "2b": [("normal force: G33 = 0.05 vs 0.1, largest difference / mean", "0 (coincide)")],
    "3a": [("mu %s (G33 = 0.1)" % k, PAPER["mu_" + k]) for k in ("mean", "min", "max")],
    "3b": [("mean mu at 5 uN (142 nN)", PAPER["mu_5uN"]),
           ("mean mu at 80 uN (2276 nN)", PAPER["mu_80uN"])],
    "4a": [("mu of the orientations: largest difference / mean", "0 (coincide)")],
    "4b": [("largest change of a mean G_ij over the run / G11", "0 (very little)")],
    "5c": [("N_am = 3: mean mu over N_wl", PAPER["sin3_mean"]),
           ("N_am = 3: largest max mu", PAPER["sin3_max"])],
    "5d": [("mean mu against N_am: intercept", PAPER["sin_intercept"]),
           ("slope per N_am (paper: (0.579 - 0.163)/3)", PAPER["sin_slope"])],
}
MAKERS = {"2a": lambda c, o: fig_2("a", c, o), "2b": lambda c, o: fig_2("b", c, o),
          "3a": fig_3a, "3b": fig_3b, "4a": fig_4a, "4b": fig_4b, "5c": fig_5c,
          "5d": fig_5d}


# ---------------------------------------------------------------------------- driver

def make_figures(mode="quick", out="figures", figures=None, np_=2, mpirun="mpirun",
                 lmp=None, examples=None, pot=None, force=False, timeout=3600,
                 dry_run=False, say=print):
    """Run the cases of `figures` (default all) and write the figures, their tables and
    the summary into `out`; returns the summary rows (lists of 6 strings)."""
    figures = figures or FIGURES
    examples = find_examples(examples)
    out = os.path.abspath(out)
    ctx = {"examples": examples, "lmp": find_lmp(lmp), "pot": find_pot(pot, examples),
           "out": out, "rundir": os.path.join(out, "runs"), "force": force, "np": np_,
           "timeout": timeout,
           "launcher": (shlex.split(mpirun) + ["-np", str(np_)]) if np_ > 1 else []}
    figs = plan(mode, figures, examples)
    layer = layer_switch(examples)
    cases = []
    for f in figures:
        for c in figs[f]:
            if c not in cases:
                cases.append(c)
    if dry_run:
        for c in cases:
            say(" ".join(shlex.quote(x) for x in command(c, ctx)))
        return []
    os.makedirs(ctx["rundir"], exist_ok=True)
    say("asph-figures: %s mode, %d runs of lmp_asph (%s) on %d rank(s) in %s" % (
        mode, len(cases), ctx["lmp"], np_, ctx["rundir"]))
    t0 = time.time()
    for c in cases:
        if c.example == "sinusoidal" and not layer:
            c.status = "not available"
            c.error = ("examples/common has no contact-layer switch (variable layer): "
                       "the band layer cannot be run")
            continue
        run_case(c, ctx, say)
    wall = time.time() - t0
    rows = []
    for f in FIGURES:
        if f not in figs:
            rows += [[f, q, _paper_cell(p), "not run (--only)", "-", ""]
                     for q, p in PLACEHOLDER[f]]
            continue
        bad = [c for c in figs[f] if not c.ok]
        if bad or not figs[f]:
            why = bad[0].error if bad else "no data files"
            rows += [[f, q, _paper_cell(p),
                      "not available (%s)" % why, "-", ""] for q, p in PLACEHOLDER[f]]
            continue
        try:
            rows += [r.cells() for r in MAKERS[f](figs[f], out)]
        except (KeyError, ValueError, IndexError, analysis.AnalysisError) as e:
            say("asph-figures: Fig. %s: %s: %s" % (f, type(e).__name__, e))
            rows += [[f, q, _paper_cell(p),
                      "not available (%s: %s)" % (type(e).__name__, e), "-", ""]
                     for q, p in PLACEHOLDER[f]]
    write_summary(out, rows, mode, cases, wall)
    return rows


def summary_markdown(rows):
    head = ["figure", "quantity", "paper", "ours", "within 10 %", "note"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def write_summary(out, rows, mode, cases, wall):
    with open(os.path.join(out, "summary.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["figure", "quantity", "paper", "ours", "within_10_percent", "note"])
        w.writerows(rows)
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write("# The paper's figures: ours beside the paper's (%s mode)\n\n" % mode)
        f.write(summary_markdown(rows) + "\n")
    with open(os.path.join(out, "runs.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "status", "wall_s", "log", "error"])
        for c in cases:
            w.writerow([c.name, c.status, "%.1f" % c.wall,
                        os.path.relpath(c.log, out) if c.log else "", c.error])
    with open(os.path.join(out, "runs.csv"), "a") as f:
        f.write("# total wall time of this invocation's runs: %.0f s\n" % wall)


def main(argv=None):
    import argparse

    ap = argparse.ArgumentParser(
        prog="asph-figures",
        description="Run the small-system cases of examples/ in the reading "
        "paper-numbers and write, for each quantitative figure of the paper (Fig. 2a, "
        "2b, 3a, 3b, 4a, 4b, 5c, 5d), a PNG and a CSV table of ours beside the paper's "
        "numbers, and a summary table (summary.md, summary.csv: figure, quantity, "
        "paper, ours, within 10 %, note), which is also printed.",
        epilog="Examples:\n  asph-figures --quick -o figures\n"
        "  asph-figures -o figures-full --np 2\n"
        "  asph-figures --quick --only 2a 3a 4b -o fig-smooth\nSee doc/tools.md.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    add_version(ap)
    ap.add_argument("--quick", action="store_true",
                    help="shorter slides (2.5 um) and fewer cases, Fig. 5d at N_wl = 12: "
                    "a few minutes on 2 cores (default: the full set, 10 um smooth, 5 um "
                    "sinusoidal, Fig. 5d at N_wl = 40 over 3 um)")
    ap.add_argument("-o", "--output", default="figures", metavar="DIR",
                    help="output directory: figures, tables, summary; the runs in "
                    "OUTPUT/runs (default ./figures)")
    ap.add_argument("--only", nargs="+", choices=FIGURES, metavar="FIG",
                    help="make only these figures (%s); the others' summary rows say "
                    "'not run'" % ", ".join(FIGURES))
    ap.add_argument("--np", type=int, default=2, dest="np_", metavar="N",
                    help="MPI ranks per run (default 2; 1: no mpirun)")
    ap.add_argument("--mpirun", default="mpirun", metavar="CMD",
                    help="MPI launcher command, '-np N' is added (default mpirun)")
    ap.add_argument("--lmp", help="lmp_asph executable (default: $ASPHTRIBO_LMP_ASPH, the "
                    "asphtribo module's, build/lmp_asph, or lmp_asph on PATH)")
    ap.add_argument("--examples", metavar="DIR", help="the examples folder (default: the source tree's "
                    "or the installed share/asphtribo/examples)")
    ap.add_argument("--pot", metavar="FILE", help="material file (default: potentials/SiO2_alpha.asph)")
    ap.add_argument("--force", action="store_true",
                    help="run every case again, even if its complete log is in OUTPUT/runs")
    ap.add_argument("--timeout", type=float, default=3600, metavar="S",
                    help="seconds allowed per run (default 3600)")
    ap.add_argument("--dry-run", action="store_true",
                    help="print the lmp_asph commands and stop")
    ap.add_argument("--beyond", action="store_true",
                    help="instead: the model's own friction with -var damping boundary "
                    "(not the paper's), plots and tables from the reference logs in "
                    "examples/smooth and examples/corrugation (asphtribo_tools.beyond); "
                    "runs nothing")
    a = ap.parse_args(argv)
    if a.beyond:
        from . import beyond
        try:
            return beyond.main(find_examples(a.examples), a.output)
        except (FiguresError, analysis.AnalysisError, OSError) as e:
            print("asph-figures: error: %s" % e, file=sys.stderr)
            return 2
    try:
        rows = make_figures("quick" if a.quick else "full", a.output, a.only, a.np_,
                            a.mpirun, a.lmp, a.examples, a.pot, a.force, a.timeout,
                            a.dry_run)
    except (FiguresError, analysis.AnalysisError, OSError) as e:
        print("asph-figures: error: %s" % e, file=sys.stderr)
        return 2
    if rows:
        print(summary_markdown(rows))
        print("asph-figures: figures, tables and summary.md in %s" %
              os.path.abspath(a.output))
    return 0
