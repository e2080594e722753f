#!/usr/bin/env python3
"""The corrugation runs in one table and one figure: for each log of in.corrugation
(N_am = 0..3 at N_wl = 8), mean mu over the last whole wavelengths of sliding, the
energy balance over them (asph-analyze friction / energy --period), where the anchors'
work went, and the geometric estimate from the sinusoid's slope.

    python3 summary.py [LOG ...]      (default: log.*.corrugation-am*-wl8.g++.2)

Writes corrugation.csv and corrugation.png here; needs tools/ on PYTHONPATH."""

import csv
import glob
import math
import os
import re
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
from asphtribo_tools.analysis import energy_analysis, friction_analysis, load_series  # noqa

A_X, C_Z = 0.7374, 0.7373          # |l_a|, |l_c|, um


def geometry(n_am, n_wl):
    """mean |dz/dx| = 4 A / lambda of z = A sin(2 pi x / lambda), and tan of the mean
    slope angle, mean |atan(dz/dx)|."""
    lam, amp = n_wl * A_X, n_am * C_Z
    x = np.linspace(0.0, lam, 20001)
    s = amp * 2 * np.pi / lam * np.cos(2 * np.pi * x / lam)
    return 4 * amp / lam, math.tan(float(np.mean(np.abs(np.arctan(s)))))


def row(log):
    m = re.search(r"am(\d+)-wl(\d+)", log)
    n_am, n_wl = int(m.group(1)), int(m.group(2))
    s = load_series(log)
    lam = n_wl * A_X
    kw = dict(distance="f_spr[5]", period=lam)
    f = friction_analysis(s, **kw)
    auto = friction_analysis(s, distance="f_spr[5]", period="auto")["period"]["period"]
    e = energy_analysis(s, parts=("f_dsl", "f_dsb"), **kw)
    w0, w1 = f["period"]["window"]
    inside = (s["f_spr[5]"] >= w0 - 1e-9) & (s["f_spr[5]"] <= w1 + 1e-9)
    load = float(np.mean(s["c_fall[2]"][inside]))
    d, sh = e["delta"], e["share_of_W_in"]
    slope, tan_angle = geometry(n_am, n_wl)
    out = {"N_am": n_am, "N_wl": n_wl, "log": os.path.basename(log), "status": "ok",
           "wavelength_um": lam, "periods": f["period"]["n_periods"],
           "window_from_um": f["period"]["window"][0], "window_to_um": f["period"]["window"][1],
           "period_auto_um": auto,
           "mu_mean": f["mu"]["mean"], "mu_min": f["mu"]["min"], "mu_max": f["mu"]["max"],
           "ffri_mean_nN": f["ffri"]["mean"], "fnor_mean_nN": f["fnor"]["mean"],
           "load_nN": load,
           # the slider's mean height: U_load = -load <z>, so its range / load
           "z_range_nm": 1e3 * float(np.ptp(s["c_en[8]"][inside])) / load,
           "mean_abs_slope": slope, "tan_mean_angle": tan_angle}
    for k in ("W_in", "E_damp", "Q_out", "KE", "U", "U_spr", "U_con", "U_load", "Q_visc"):
        out["d" + k] = d[k]
    out["df_dsl"], out["df_dsb"] = e["parts"]["f_dsl"], e["parts"]["f_dsb"]
    out["residual_rel"] = e["relative_residual"]
    for k in ("f_dsl", "f_dsb", "Q_visc", "U_con", "U_load"):
        out["share_" + k] = sh.get(k, math.nan)
    # the springs' mean pull on the slider: W_in per um of sliding (n - 1 periods)
    span = (e["window"][1] - e["window"][0]) - lam
    out["drag_nN"] = d["W_in"] / span if span > 0 else math.nan
    out["mu_drag"] = out["drag_nN"] / load
    return out, s


def main(argv):
    logs = argv or sorted(glob.glob(os.path.join(HERE, "log.*.corrugation-am*-wl8.g++.2")))
    rows, series = [], []
    for log in logs:
        r, s = row(log)
        rows.append(r)
        series.append(s)
    with open(os.path.join(HERE, "corrugation.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: ("%.6g" % v if isinstance(v, float) else v) for k, v in r.items()})
    for r in rows:
        print("N_am %d: mu %.5f [%.4f, %.4f] over %d x %.4g um (auto period %.4g um); "
              "W_in %.4g: slider damping %.4g, substrate damping %.4g, viscous %.3g, "
              "U_con %.4g, residual %.2g; the springs' mean drag %.3g nN = %.2g load; height "
              "range %.2g nm; mean |dz/dx| %.3f, tan(mean angle) %.3f"
              % (r["N_am"], r["mu_mean"], r["mu_min"], r["mu_max"], r["periods"],
                 r["wavelength_um"], r["period_auto_um"], r["dW_in"], r["df_dsl"],
                 r["df_dsb"], r["dQ_visc"], r["dU_con"], r["residual_rel"],
                 r["drag_nN"], r["mu_drag"], r["z_range_nm"],
                 r["mean_abs_slope"], r["tan_mean_angle"]))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    for r, s in zip(rows, series):
        d = s["f_spr[5]"]
        lab = "N_am = %d" % r["N_am"]
        ax[0].plot(d, s["c_fric[3]"], lw=0.8, label="%s: mean %.1e" % (lab, r["mu_mean"]))
        ax[1].plot(d, s["c_en[1]"], lw=1.2, label=lab + ": W_in")
        ax[1].plot(d, s["f_dsb"], lw=0.8, ls="--", color=ax[1].lines[-1].get_color())
        ax[2].plot(d, s["c_en[7]"] - s["c_en[7]"][0], lw=0.8, label=lab + ": U_con")
        ax[2].plot(d, s["f_dsl"], lw=0.8, ls="--", color=ax[2].lines[-1].get_color())
    w0, w1 = rows[0]["window_from_um"], rows[0]["window_to_um"]
    for a in ax:
        a.axvspan(w0, w1, color="0.92", zorder=0)
    ax[0].set_ylabel("mu (contact layer)")
    ax[1].set_ylabel("W_in (solid), substrate\ndamping f_dsb (dashed), 1e-15 J")
    ax[2].set_ylabel("U_con - U_con(0) (solid),\nslider damping f_dsl (dashed), 1e-15 J")
    ax[2].set_xlabel("sliding distance (um); shaded: the whole wavelengths analysed")
    for a in ax:
        a.legend(fontsize=7, loc="best")
    ax[0].set_title("corrugation along x, N_wl = 8 (lambda = 5.90 um), reading default")
    fig.tight_layout()
    fig.savefig(os.path.join(HERE, "corrugation.png"), dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
