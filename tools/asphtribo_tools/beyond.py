"""asph-figures --beyond: the model's own friction with the dissipation away from the
interface (`-var damping boundary` of examples/common), from the reference logs in
examples/smooth and examples/corrugation. Not the paper's: the paper damps every
slider particle towards V (its eq. 17).

Every number is read over whole periods of the steady window (the last 80 % of the
sliding): the lattice spacing for the smooth contact, the wavelength for the
corrugation (asph-analyze's --period, analysis.period_window): the means of mu as
integrals over them, each energy term's change as the difference of its means over
the last and the first period (analysis.energy_analysis)."""

import csv
import glob
import math
import os

import numpy as np

from . import analysis

LATTICE = 0.7374      # |l_a|, um: the period of the smooth contact
LC = 0.7373           # |l_c|, um: the amplitude unit of the corrugation
WAVE = 8 * LATTICE    # N_wl = 8: the corrugation's wavelength, um
STAMP = "25Dec26"

# (case, folder, log name part, group, parameters, period)
CASES = [
    ("smooth", "smooth", "beyond-smooth", "smooth", {"V": 50}, LATTICE),
    ("am0", "corrugation", "beyond-corrugation-am0", "corrugation", {"N_am": 0}, WAVE),
    ("am1", "corrugation", "beyond-corrugation-am1", "corrugation", {"N_am": 1}, WAVE),
    ("am2", "corrugation", "beyond-corrugation-am2", "corrugation", {"N_am": 2}, WAVE),
    ("am3", "corrugation", "beyond-corrugation-am3", "corrugation", {"N_am": 3}, WAVE),
    ("V16", "smooth", "beyond-smooth-V16", "speed", {"V": 16}, LATTICE),
    ("V50", "smooth", "beyond-smooth", "speed", {"V": 50}, LATTICE),
    ("V160", "smooth", "beyond-smooth-V160-cfl0.03", "speed", {"V": 160, "cfl": 0.03},
     LATTICE),
    ("V160_cfl0.1", "smooth", "beyond-smooth-V160-cfl0.1", "time step", {"V": 160, "cfl": 0.1},
     LATTICE),
    ("V160_cfl0.3", "smooth", "beyond-smooth-V160", "time step", {"V": 160, "cfl": 0.3},
     LATTICE),
    ("G010", "smooth", "beyond-smooth", "shape", {"G33": 0.1, "angles": "0 0 0"}, LATTICE),
    ("G005", "smooth", "beyond-smooth-G005", "shape", {"G33": 0.05, "angles": "0 0 0"}, LATTICE),
    ("o_0_0_30", "smooth", "beyond-smooth-o_0_0_30", "shape",
     {"G33": 0.05, "angles": "0 0 30"}, LATTICE),
    ("o_0_0_60", "smooth", "beyond-smooth-o_0_0_60", "shape",
     {"G33": 0.05, "angles": "0 0 60"}, LATTICE),
    ("o_45_45_45", "smooth", "beyond-smooth-o_45_45_45", "shape",
     {"G33": 0.05, "angles": "45 45 45"}, LATTICE),
    ("G020", "smooth", "beyond-smooth-G020", "shape", {"G33": 0.2, "angles": "0 0 0"}, LATTICE),
]
PARTS = ("f_dsl", "f_dsb")
SHARES = ("f_dsl", "f_dsb", "Q_visc", "KE", "U", "U_spr", "U_con", "U_load")


def find_log(examples, folder, part):
    """the reference log of a case (log.<date>.<part>.g++.<ranks>), or None"""
    hits = sorted(glob.glob(os.path.join(examples, folder, "log.*.%s.g++.*" % part)))
    return hits[-1] if hits else None


def geometric(n_am):
    """tan of the mean slope of z = A sin(2 pi x / lambda): mean |dz/dx| = 4 A / lambda"""
    return 4 * n_am * LC / WAVE


def analyse(path, period):
    """friction, energy balance, height and contact-layer velocity of one log over the
    whole periods of its steady window"""
    s = analysis.load_series(path)
    fr = analysis.friction_analysis(s, distance="f_spr[5]", period=period)
    en = analysis.energy_analysis(s, parts=PARTS, distance="f_spr[5]", period=period)
    d = s["f_spr[5]"]
    w0, w1 = fr["period"]["window"]
    m = (d >= w0 - 1e-9) & (d <= w1 + 1e-9)
    out = {"log": path, "series": s, "window": (w0, w1), "n_periods": fr["period"]["n_periods"],
           "period": fr["period"]["period"],
           "mu": fr["mu"], "ffri": fr["ffri"], "fnor": fr["fnor"],
           "stick_slip": fr["stick_slip"], "energy": en,
           # the normal force on the whole slider (contacts; = the load on average)
           "load": analysis.window_mean(d, s["c_fall[2]"], w0, w1)}
    if "v_zsl" in s:
        z = s["v_zsl"]
        out["z"] = {"min": float(z[m].min()), "max": float(z[m].max()),
                    "change": float(analysis.window_mean(d, z, w1 - period, w1)
                                    - analysis.window_mean(d, z, w0, w0 + period))}
    if "v_zsc" in s and "v_zbc" in s:
        g = s["v_zsc"] - s["v_zbc"]
        out["gap"] = {"start": float(g[0]), "end": float(g[-1]),
                      "min": float(g[m].min()), "max": float(g[m].max())}
        for k, c in (("zsc", "v_zsc"), ("zbc", "v_zbc")):
            out[k] = {"change": float(s[c][-1] - s[c][0])}
    if "v_vxc" in s:
        v = s["v_vxc"]
        out["vxc"] = {"min": float(v[m].min()), "max": float(v[m].max())}
    return out


def collect(examples):
    """{case: result} for the cases whose log is present; the missing ones listed (a log
    that several cases share is read and analysed once)"""
    res, missing, done = {}, [], {}
    for case, folder, part, group, par, period in CASES:
        path = find_log(examples, folder, part)
        if path is None:
            missing.append(case)
            continue
        if (path, period) not in done:
            done[path, period] = analyse(path, period)
        res[case] = dict(done[path, period], case=case, group=group, params=par)
    return res, missing


def rows(res):
    """one table row per case: the numbers of doc/results.md's beyond section"""
    out = []
    for case, _, _, group, par, _ in CASES:
        r = res.get(case)
        if r is None:
            continue
        en = r["energy"]
        w = en["delta"]["W_in"]
        sh = en["share_of_W_in"]
        row = {"case": case, "group": group,
               "params": " ".join("%s=%s" % kv for kv in par.items()),
               "log": os.path.basename(r["log"]),
               "window_um": "%.3f-%.3f" % r["window"], "n_periods": r["n_periods"],
               "mu_mean": r["mu"]["mean"], "mu_min": r["mu"]["min"],
               "mu_max": r["mu"]["max"], "fnor_mean": r["fnor"]["mean"],
               # mean F_fri over mean F_nor: robust where F_nor nearly vanishes
               "mu_of_means": r["ffri"]["mean"] / r["fnor"]["mean"],
               # the anchors' drag: W_in per distance over the whole slider's F_nor
               "mu_work": w / ((r["n_periods"] - 1) * r["period"] * r["load"]),
               "fnor_slider_mean": r["load"],
               "stick_slip": r["stick_slip"]["ratio"] if r["stick_slip"] else math.nan,
               "W_in_per_period": w / max(r["n_periods"] - 1, 1),
               "residual_rel": en["relative_residual"]}
        per = 1.0 / max(r["n_periods"] - 1, 1)
        for k in SHARES:
            v = en["parts"][k] if k in en["parts"] else en["delta"][k]
            row["per_period_" + k] = v * per
            row["share_" + k] = sh.get(k, math.nan)
        if group == "corrugation":
            row["tan_mean_slope"] = geometric(par["N_am"])
        if "z" in r:
            row.update(z_min=r["z"]["min"], z_max=r["z"]["max"], z_change=r["z"]["change"])
        if "gap" in r:
            row.update(gap_start=r["gap"]["start"], gap_end=r["gap"]["end"],
                       slider_contact_dz=r["zsc"]["change"],
                       substrate_contact_dz=r["zbc"]["change"])
        if "vxc" in r:
            row.update(vxc_min=r["vxc"]["min"], vxc_max=r["vxc"]["max"])
        out.append(row)
    return out


def write_table(path, table):
    keys = []
    for r in table:
        keys += [k for k in r if k not in keys]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, keys)
        w.writeheader()
        for r in table:
            w.writerow({k: ("%.6g" % v if isinstance(v, float) else v) for k, v in r.items()})


def _series(r):
    """the thermo series of a result (read again only for a bare {"log": path})"""
    return r["series"] if "series" in r else analysis.load_series(r["log"])


def _curve(ax, r, label, col="c_fric[3]"):
    s = _series(r)
    ax.plot(s["f_spr[5]"], s[col], lw=0.7, label=label)


def _drag(r):
    """the anchors' work per sliding distance over the whole slider's normal force"""
    en = r["energy"]
    return en["delta"]["W_in"] / ((r["n_periods"] - 1) * r["period"] * r["load"])


def _gap(ax, r, label, x="f_spr[5]"):
    s = _series(r)
    ax.plot(s[x], s["v_zsc"] - s["v_zbc"], lw=0.9, label=label)


def gap_plot(res, examples, out, plt):
    """the gap between the contact layers against time: the smooth runs and the same
    contact at rest (V = 0, log beyond-smooth-V0)"""
    fig, ax = plt.subplots(figsize=(6.5, 4))
    for c in ("V16", "V50", "V160", "G005", "G020"):
        if c in res and "gap" in res[c]:
            _gap(ax, res[c], c, "Time")
    v0 = find_log(examples, "smooth", "beyond-smooth-V0")
    if v0:
        _gap(ax, {"log": v0}, "V = 0 (at rest)", "Time")
    ax.set(xlabel="time (us; sliding from about 10)", ylabel="gap between the contact layers (um)")
    ax.legend(fontsize=8)
    fig.suptitle("damping boundary: the contact opens, sliding or not")
    return _save(fig, os.path.join(out, "beyond-gap.png"))


def plots(res, out, examples):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    made = []
    cor = [c for c in ("am0", "am1", "am2", "am3") if c in res]
    if cor:
        fig, ax = plt.subplots(1, 3, figsize=(14, 4))
        for c in cor:
            _curve(ax[0], res[c], "N_am = %d" % res[c]["params"]["N_am"])
            _gap(ax[1], res[c], "N_am = %d" % res[c]["params"]["N_am"])
        n = [res[c]["params"]["N_am"] for c in cor]
        ax[2].plot(n, [res[c]["ffri"]["mean"] / res[c]["fnor"]["mean"] for c in cor], "o-",
                   label="model, <F_fri>/<F_nor> (contact layer)")
        ax[2].plot(n, [_drag(res[c]) for c in cor], "^-", label="model, anchors' drag W_in/(d F_nor)")
        ax[2].plot(n, [geometric(k) for k in n], "s--", label="tan(mean slope) = 4A/lambda")
        ax[0].set(xlabel="sliding distance (um)", ylabel="mu (contact layer; clipped)",
                  ylim=(-2, 2))
        ax[1].set(xlabel="sliding distance (um)", ylabel="gap <z> slider - substrate contact layer (um)")
        ax[2].set(xlabel="N_am", ylabel="friction over whole wavelengths")
        for a in ax:
            a.legend(fontsize=8)
        fig.suptitle("damping boundary, corrugation across the sliding direction (N_wl = 8)")
        made.append(_save(fig, os.path.join(out, "beyond-corrugation.png")))
    spd = [c for c in ("V16", "V50", "V160") if c in res]
    if spd:
        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        for c in spd:
            _curve(ax[0], res[c], "V = %s m/s" % res[c]["params"]["V"])
        V = [res[c]["params"]["V"] for c in spd]
        ax[1].errorbar(V, [res[c]["mu"]["mean"] for c in spd],
                       yerr=[[res[c]["mu"]["mean"] - res[c]["mu"]["min"] for c in spd],
                             [res[c]["mu"]["max"] - res[c]["mu"]["mean"] for c in spd]],
                       fmt="o-", capsize=3, label="mean [min, max]")
        ax[1].set_xscale("log")
        ax[0].set(xlabel="sliding distance (um)", ylabel="mu (contact layer)")
        ax[1].set(xlabel="V (m/s)", ylabel="mu over whole lattice periods")
        for a in ax:
            a.legend(fontsize=8)
        fig.suptitle("damping boundary, smooth contact: sliding speed")
        made.append(_save(fig, os.path.join(out, "beyond-speed.png")))
    shp = [c for c in ("G010", "G005", "o_0_0_30", "o_0_0_60", "o_45_45_45", "G020")
           if c in res]
    if shp:
        fig, ax = plt.subplots(1, 2, figsize=(11, 4))
        for c in shp:
            p = res[c]["params"]
            _curve(ax[0], res[c], "G33 %s, (%s)" % (p["G33"], p["angles"]))
        ax[1].bar(range(len(shp)), [res[c]["mu"]["mean"] for c in shp])
        ax[1].set_xticks(range(len(shp)))
        ax[1].set_xticklabels(shp, rotation=30, fontsize=8)
        ax[0].set(xlabel="sliding distance (um)", ylabel="mu (contact layer)")
        ax[1].set(ylabel="mean mu over whole lattice periods")
        ax[0].legend(fontsize=7)
        fig.suptitle("damping boundary, smooth contact: kernel shape and orientation")
        made.append(_save(fig, os.path.join(out, "beyond-shapes.png")))
    if res:
        made.append(gap_plot(res, examples, out, plt))
        cases = [c for c, *_ in CASES if c in res and c not in ("V50", "G010")]
        fig, ax = plt.subplots(figsize=(12, 4.5))
        terms = ("W_in",) + SHARES
        width = 0.8 / len(terms)
        for j, k in enumerate(terms):
            v = []
            for c in cases:
                en, n = res[c]["energy"], res[c]["n_periods"]
                d = en["parts"][k] if k in en["parts"] else en["delta"][k]
                v.append(d / max(n - 1, 1))
            ax.bar(np.arange(len(cases)) + (j - len(terms) / 2) * width, v, width, label=k)
        ax.axhline(0, color="k", lw=0.5)
        ax.set_yscale("symlog", linthresh=0.01)
        ax.set_xticks(range(len(cases)))
        ax.set_xticklabels(cases, rotation=30, fontsize=8)
        ax.set(ylabel="change per period (1e-15 J)")
        ax.legend(fontsize=7, ncol=5)
        fig.suptitle("damping boundary: the energy balance per period (lattice spacing or "
                     "wavelength); f_dsl, f_dsb: energy the dampings removed")
        made.append(_save(fig, os.path.join(out, "beyond-energy.png")))
    return made


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    import matplotlib.pyplot as plt
    plt.close(fig)
    return path


def markdown(table):
    """the main columns: mu, the gap, and each energy term's change per period
    (1e-15 J; the anchors' work W_in and where it went)"""
    terms = ("f_dsl", "f_dsb", "Q_visc", "KE", "U", "U_con", "U_load")
    lines = ["| case | parameters | mean mu [min, max] | <F_fri>/<F_nor> | W_in/(d F_nor) | "
             "tan(mean slope) | gap start -> end (um) | W_in | " + " | ".join(terms) +
             " | residual / largest flow |",
             "|---" * (9 + len(terms)) + "|"]
    for r in table:
        cells = [r["case"], r["params"],
                 "%.3g [%.3g, %.3g]" % (r["mu_mean"], r["mu_min"], r["mu_max"]),
                 "%.3g" % r["mu_of_means"], "%.2g" % r["mu_work"],
                 "%.3f" % r["tan_mean_slope"] if "tan_mean_slope" in r else "-",
                 "%.3f -> %.3f" % (r["gap_start"], r["gap_end"]) if "gap_start" in r else "-",
                 "%.3g" % r["W_in_per_period"]]
        cells += ["%.3g" % r["per_period_" + k] for k in terms]
        cells.append("%.1e" % r["residual_rel"])
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def make_beyond(examples, out):
    """the tables (beyond.csv, beyond.md) and plots of the beyond section from the
    reference logs; returns the table rows and the cases without a log"""
    os.makedirs(out, exist_ok=True)
    res, missing = collect(examples)
    table = rows(res)
    write_table(os.path.join(out, "beyond.csv"), table)
    with open(os.path.join(out, "beyond.md"), "w") as f:
        f.write("# damping boundary: the model's own friction (not the paper's)\n\n")
        f.write(markdown(table) + "\n")
        if missing:
            f.write("\nno log for: %s\n" % ", ".join(missing))
    plots(res, out, examples)
    return table, missing


def main(examples, out):
    """asph-figures --beyond: write OUT/beyond.csv, beyond.md and the beyond-*.png plots;
    0, or 2 when no log of these runs is there"""
    table, missing = make_beyond(examples, out)
    if not table:
        print("asph-figures --beyond: no reference log of a damping boundary run in %s "
              "(examples/smooth, examples/corrugation: log.*.beyond-*.g++.*)" % examples)
        return 2
    print(markdown(table))
    if missing:
        print("no log for: %s" % ", ".join(missing))
    print("asph-figures --beyond: beyond.csv, beyond.md and beyond-*.png in %s"
          % os.path.abspath(out))
    return 0
