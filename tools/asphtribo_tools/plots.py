"""The paper's figures as PNG (matplotlib, Agg backend).

* ``friction``: F_fri, F_nor and mu against sliding distance (paper Fig. 2a, 2b, 3a,
  4a), one curve per input file; the steady window of asph-analyze is shaded.
* ``load``: mean mu against the load, with the linear fit (Fig. 3b).
* ``wavelength`` / ``amplitude``: mean mu against N_wl / N_am, with the fit; the
  amplitude plot marks the fit's value at N_am = 0 (Fig. 5c, 5d).
* ``gtensor``: mean G_ij against time (Fig. 4b).
* ``particles``: one frame of a dump, each particle's kernel ellipsoid seen along one
  axis, coloured by a column (module :mod:`asphtribo_tools.particles`).

Every figure is ``size`` inches (default 8 x 6) at ``dpi`` (default 100), so its PNG is
exactly 800 x 600 pixels by default (no tight bounding box).
"""

import os
import sys

import numpy as np

from . import analysis
from . import particles
from .common import pyplot, save_png


# coinciding curves (the paper's shapes and orientations) stay visible
LINESTYLES = ["-", "--", "-.", ":"]


def _scale_force(unit):
    return {"uN": 1e-3, "nN": 1.0, "mN": 1e-6}[unit]


def friction_plot(files, output, labels=None, size=(8, 6), dpi=100, force_unit="uN",
                  title=None, shade=True, join=False, **kw):
    """F_fri, F_nor and mu against sliding distance; kw: analysis.friction_analysis
    column and window options. join: the files are one run and its continuations,
    drawn as one curve (analysis.join_runs)."""
    plt = pyplot()
    run = kw.pop("run", "last")
    if join:
        runs = [analysis.load_runs(files, run)]
        labels = labels or [" + ".join(os.path.basename(f) for f in files)]
    else:
        runs = [analysis.load_series(f, run) for f in files]
        labels = labels or [os.path.basename(f) for f in files]
    fig, axes = plt.subplots(3, 1, figsize=size, sharex=True)
    s = _scale_force(force_unit)
    for n, (ser, lab) in enumerate(zip(runs, labels)):
        ls = LINESTYLES[n % len(LINESTYLES)]
        fkw = {k: kw[k] for k in ("time", "step", "dt", "ffri", "fnor", "mu", "distance",
                                  "V", "t0") if k in kw}
        a = analysis.friction_series(ser, **fkw)
        r = analysis.friction_analysis(ser, **kw)
        d = a["d"]
        if a["ffri"] is not None:
            axes[0].plot(d, a["ffri"] * s, ls, lw=1, label=lab)
        if a["fnor"] is not None:
            axes[1].plot(d, a["fnor"] * s, ls, lw=1, label=lab)
        axes[2].plot(d, a["mu"], ls, lw=1, label="%s (steady mean %.4g)" % (lab,
                                                                         r["mu"]["mean"]))
        if shade and n == 0:
            for k, ax in enumerate(axes):
                ax.axvspan(np.nanmin(d), r["steady_from_distance"], color="0.9", zorder=0,
                           label="transient (not in the statistics)" if k == 2 else None)
    axes[0].set_ylabel("friction force (%s)" % force_unit)
    axes[1].set_ylabel("normal force (%s)" % force_unit)
    axes[2].set_ylabel("friction coefficient")
    axes[2].set_xlabel("sliding distance (um)")
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[2].legend(fontsize="small")
    if title:
        axes[0].set_title(title)
    fig.tight_layout()   # keeps the figure size: the PNG is size * dpi pixels
    return save_png(fig, output, dpi)


def xy_fit_plot(csvfile, x, y, output, from_logs=False, status="ok", size=(8, 6),
                dpi=100, xlabel=None, ylabel="mean friction coefficient", xscale=1.0,
                fit=True, mark_zero=False, title=None, **kw):
    """A sweep's y (default mu_mean) against x, with the linear fit y = a x + b."""
    plt = pyplot()
    xs, ys = analysis.sweep_points(csvfile, x, y, status, from_logs, **kw)
    xs = xs * xscale
    fig, ax = plt.subplots(figsize=size)
    ax.plot(xs, ys, "o", ms=7, label="simulation")
    if fit and np.isfinite(xs).sum() >= 2 and np.ptp(xs[np.isfinite(xs)]) > 0:
        r = analysis.linear_fit(xs, ys)
        lo = 0.0 if mark_zero else r["x_min"]
        xx = np.linspace(min(lo, r["x_min"]), r["x_max"], 50)
        ax.plot(xx, r["slope"] * xx + r["intercept"], "-", lw=1.5,
                label="fit: %.4g x + %.4g (r$^2$ = %.3f)" % (r["slope"], r["intercept"],
                                                             r["r2"]))
        if mark_zero:
            ax.plot([0], [r["intercept"]], "s", ms=8, mfc="none",
                    label="%s -> 0: %.4g" % (x, r["intercept"]))
    ax.set_xlabel(xlabel or x)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend()
    if title:
        ax.set_title(title)
    fig.tight_layout()   # keeps the figure size: the PNG is size * dpi pixels
    return save_png(fig, output, dpi)


def g_columns(series):
    """Columns holding mean G_ij: names ending in G11, G_12, g23, ..., [i] ordered ij."""
    found = []
    for c in series:
        m = analysis.G_COLUMN_RE.search(c)
        if m:
            found.append((int(m.group(1)), int(m.group(2)), c))
    return [c for _, _, c in sorted(found)]


def gtensor_plot(file, output, columns=None, labels=None, time=None, relative=False,
                 size=(8, 6), dpi=100, run="last", title=None):
    """Mean G_ij against time: diagonal and off-diagonal elements in two panels (their
    scales differ); relative: G_ij(t) - G_ij(0), one panel."""
    plt = pyplot()
    ser = analysis.load_series(file, run)
    cols = columns or g_columns(ser)
    if not cols:
        raise analysis.AnalysisError("%s: no G columns (names like v_G11, G_12, g33); give "
                                     "--columns (columns: %s)" % (file, ", ".join(ser)))
    for c in cols:
        if c not in ser:
            raise analysis.AnalysisError("%s: no column %r" % (file, c))
    ct = analysis.find_column(ser, time, "time")
    if ct is None:
        raise analysis.AnalysisError("%s: no time column; give --time" % file)
    labels = labels or cols
    diag = [c for c in cols if _is_diag(c)]
    off = [c for c in cols if c not in diag]
    panels = [p for p in (diag, off) if p] if not relative else [cols]
    fig, axes = plt.subplots(len(panels), 1, figsize=size, sharex=True, squeeze=False)
    axes = axes[:, 0]
    lab = dict(zip(cols, labels))
    for ax, group in zip(axes, panels):
        for n, c in enumerate(group):
            v = ser[c] - (ser[c][0] if relative else 0.0)
            ax.plot(ser[ct], v, LINESTYLES[n % len(LINESTYLES)], lw=1.2, label=lab[c])
        ax.grid(alpha=0.3)
        ax.legend(ncol=3, fontsize="small")
        if relative:
            ax.set_ylabel("mean G_ij - G_ij(0) (1/um)")
        else:
            ax.set_ylabel("mean G_ij, %s (1/um)" % ("i = j" if group is diag else "i != j"))
    axes[-1].set_xlabel("time (us)")
    if title:
        axes[0].set_title(title)
    fig.tight_layout()   # keeps the figure size: the PNG is size * dpi pixels
    return save_png(fig, output, dpi)


def _is_diag(c):
    m = analysis.G_COLUMN_RE.search(c)
    return bool(m) and m.group(1) == m.group(2)


def _size(s):
    import argparse
    try:
        w, h = s.lower().split("x")
        return float(w), float(h)
    except ValueError:
        raise argparse.ArgumentTypeError("%r: give WxH in inches, e.g. 8x6" % s) from None


def _scale_arg(s):
    import argparse
    if s == "auto":
        return s
    try:
        v = float(s)
    except ValueError:
        v = -1.0
    if not v > 0:
        raise argparse.ArgumentTypeError("%r: 'auto' or a number > 0" % s)
    return v


def _particles_args(sub):
    p = sub.add_parser("particles", help="a dump's particles as ellipses (OVITO's ellipsoids "
                       "seen along one axis), coloured by a column")
    p.add_argument("dump", help="LAMMPS text dump with x y z and compute asph/atom's "
                   "c_ID[24] ... c_ID[30] (doc/compute_asph_atom.md)")
    p.add_argument("-o", "--output", help="PNG file (default: DUMP.png)")
    p.add_argument("--color", default="type",
                   help="dump column that colours the particles (default type), e.g. c_a[16]")
    p.add_argument("--frame", type=int, default=-1,
                   help="frame index in the dump, 0 = first, negative from the end "
                   "(default -1, the last)")
    p.add_argument("--view", default="xz", choices=("xz", "yz", "xy"),
                   help="the two lab axes in the picture, horizontal first; the particles "
                   "are seen along the third (default xz: the side view, sliding to the right)")
    p.add_argument("--depth", nargs=2, type=float, metavar=("LO", "HI"),
                   help="only particles with the third coordinate in [LO, HI] "
                   "(default: all; the nearest are drawn on top)")
    p.add_argument("--scale", type=_scale_arg, default="auto",
                   help="multiply the radii by this; auto (default): the median largest "
                   "radius becomes half the median nearest-neighbour distance")
    p.add_argument("--radii", nargs=3, metavar="COL",
                   help="the three radius columns (default: c_ID[24..26], or LAMMPS' "
                   "shapex shapey shapez halved)")
    p.add_argument("--quat", nargs=4, metavar="COL",
                   help="the quaternion columns, X Y Z W (default: c_ID[27..30], or "
                   "quati quatj quatk quatw)")
    p.add_argument("--cmap", default="viridis",
                   help="matplotlib colour map for a continuous column (default viridis)")
    p.add_argument("--range", nargs=2, type=float, metavar=("LO", "HI"), dest="crange",
                   help="colour scale limits (default: the column's min and max)")
    p.add_argument("--clabel", help="colour bar label (default: the column's name)")
    p.add_argument("--size", type=_size, default=(8, 4), help="inches WxH (default 8x4)")
    p.add_argument("--dpi", type=float, default=100, help="dots per inch (default 100)")
    p.add_argument("--title", help="figure title (default: file, step, count, radius factor)")
    return p


def _parser():
    import argparse

    from . import add_version

    ap = argparse.ArgumentParser(
        prog="asph-plot",
        description="Draw the paper's figures as PNG from LAMMPS logs, CSV files and sweep "
        "CSVs: friction (F_fri, F_nor, mu vs sliding distance), load, wavelength, "
        "amplitude (mean mu vs the swept variable, with the linear fit), gtensor (mean "
        "G_ij vs time); and particles (a dump's kernel ellipsoids, without OVITO).",
        epilog="Examples:\n  asph-plot friction log.g01 log.g005 --label 'G33=0.1' "
        "'G33=0.05' -o fig2.png\n  asph-plot load load.csv --x load --xscale 1e-3 "
        "--xlabel 'load (uN)' -o fig3b.png\n"
        "  asph-plot amplitude amp.csv --x N_am -o fig5d.png\n"
        "  asph-plot gtensor log.lammps -o fig4b.png\n"
        "  asph-plot particles dump.smooth --color c_a[16] -o particles.png\n"
        "See doc/tools.md.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    add_version(ap)
    sub = ap.add_subparsers(dest="cmd", required=True)

    def common(p):
        p.add_argument("-o", "--output", required=True, help="PNG file")
        p.add_argument("--size", type=_size, default=(8, 6), help="inches WxH (default 8x6)")
        p.add_argument("--dpi", type=float, default=100, help="dots per inch (default 100)")
        p.add_argument("--title", help="figure title (default: none)")

    p = sub.add_parser("friction", help="F_fri, F_nor, mu vs sliding distance")
    p.add_argument("files", nargs="+", help="LAMMPS logs or CSV files")
    p.add_argument("--label", nargs="+", help="one label per file (per run with --join)")
    p.add_argument("--join", action="store_true",
                   help="the files are one run and its continuations from restart files, "
                   "in order: one curve, joined by step as asph-analyze friction joins them")
    p.add_argument("--force-unit", choices=("uN", "nN", "mN"), default="uN",
                   help="force axis unit (data in nN, units micro; default uN)")
    analysis.add_friction_args(p)
    common(p)
    for name, x in (("load", "load"), ("wavelength", "N_wl"), ("amplitude", "N_am")):
        q = sub.add_parser(name, help="mean mu vs %s from a sweep CSV, with the fit" % x)
        q.add_argument("csv", help="sweep CSV (asph-sweep)")
        q.add_argument("--x", default=x, help="x column (default %s)" % x)
        q.add_argument("--y", default="mu_mean", help="y column (default mu_mean)")
        q.add_argument("--xscale", type=float, default=1.0, help="multiply x by this")
        q.add_argument("--xlabel", help="x-axis label (default: the swept quantity)")
        q.add_argument("--ylabel", default="mean friction coefficient",
                       help="y-axis label (default: mean friction coefficient)")
        q.add_argument("--status", default="ok",
                       help="plot rows with this status (default ok; '' for all)")
        q.add_argument("--no-fit", action="store_true", help="draw the points only, no fit")
        q.add_argument("--from-logs", action="store_true",
                       help="y = steady mean mu from each row's log")
        analysis.add_friction_args(q)
        common(q)
    g = sub.add_parser("gtensor", help="mean G_ij vs time")
    g.add_argument("file", help="LAMMPS log or CSV")
    g.add_argument("--columns", nargs="+", help="G columns (default: names like v_G11)")
    g.add_argument("--label", nargs="+", help="one legend label per column")
    g.add_argument("--time", help="time column (default Time)")
    g.add_argument("--relative", action="store_true", help="plot G_ij(t) - G_ij(0)")
    g.add_argument("--run", default="last",
                   help="log tables: last (default), all, or a table index")
    common(g)
    _particles_args(sub)
    return ap


def _plot(a):
    """Draw what the parsed arguments `a` ask for; returns the PNG's path."""
    if a.cmd == "friction":
        return friction_plot(a.files, a.output, labels=a.label, size=a.size, dpi=a.dpi,
                             force_unit=a.force_unit, title=a.title, run=a.run,
                             join=a.join, **analysis.friction_kwargs(a))
    if a.cmd == "particles":
        out, info = particles.particles_plot(
            a.dump, a.output or a.dump + ".png", color=a.color, frame=a.frame,
            view=a.view, scale=a.scale, depth=a.depth, radii=a.radii, quat=a.quat,
            cmap=a.cmap, crange=a.crange, clabel=a.clabel, size=a.size, dpi=a.dpi,
            title=a.title)
        print("frame at step %d: %d particles, radii x %.4g"
              % (info["step"], info["n"], info["scale"]))
        return out
    if a.cmd == "gtensor":
        return gtensor_plot(a.file, a.output, columns=a.columns, labels=a.label,
                            time=a.time, relative=a.relative, size=a.size, dpi=a.dpi,
                            run=a.run, title=a.title)
    default_lab = {"load": "load", "wavelength": "N_wl (wavelength / |l_b|)",
                   "amplitude": "N_am (amplitude / |l_c|)"}[a.cmd]
    kw = analysis.friction_kwargs(a) if a.from_logs else {}
    return xy_fit_plot(a.csv, a.x, a.y, a.output, from_logs=a.from_logs,
                       status=a.status or None, size=a.size, dpi=a.dpi,
                       xlabel=a.xlabel or default_lab, ylabel=a.ylabel, xscale=a.xscale,
                       fit=not a.no_fit, mark_zero=(a.cmd == "amplitude"), title=a.title,
                       **kw)


def main(argv=None):
    a = _parser().parse_args(argv)
    try:
        out = _plot(a)
    except (analysis.AnalysisError, OSError, KeyError, particles.DumpError) as e:
        print("asph-plot: error: %s" % e, file=sys.stderr)
        return 2
    print("wrote %s" % out)
    return 0
