"""Analysis of friction runs: LAMMPS logs and CSV files in, numbers out.

Reading
    ``read_log(path)`` finds every thermo table of a LAMMPS log (a header line of
    names followed by rows of as many numbers; WARNING lines inside a table are
    skipped; a table ends at "Loop time" or any other line). ``load_series(path)``
    gives one table as {column: numpy array}: from a log, by default the last run
    together with the runs just before it that have the same columns (a run split
    into pieces), the repeated first row of each continued run dropped; from a CSV
    file (recognised by a comma in its first line), its numeric columns.

Steady state
    Sliding distance d = V (t - t0) (V in m/s = um/us, t in us; t0 = the first time
    of the series unless given). The transient is the first ``skip_fraction``
    (default 0.2) of the total sliding distance, or the first ``skip_distance`` um
    when that is given; statistics are over the rest (the steady window).

Whole periods
    Sliding over a lattice (period |l_a| = 0.7374 um of sliding) or a corrugation
    makes F_fri and the stored energies oscillate; a mean or an energy difference
    over a window that ends mid-period carries part of a swing. With ``period``
    ('auto', 'lattice' or a length in um) the steady window is cut to the largest
    whole number of periods that ends at its last row: ``detect_period`` finds the
    fundamental period from the autocorrelation of the signal (mu for friction,
    U_con for the energy balance, or ``period_from``), means are integrals over
    the window (interpolated at its ends), and an energy term's change is the
    difference of its means over the window's last and first periods.

Stick and slip
    From the friction-force series F(t) in the steady window. Turning points are
    found with a reversal threshold h (a zigzag filter): a maximum is confirmed
    once F has dropped by h below it, a minimum once F has risen by h above it, and
    each turning point is the first sample at the extreme. Stick = a leg from a
    confirmed minimum to the next maximum (F rising: the contact holds while the
    springs load it); slip = a leg from a maximum to the next minimum (F dropping:
    the contact gives way, usually fast). Only complete legs between confirmed
    turning points count. Reported: the mean stick and slip durations, their ratio
    (mean stick / mean slip), the number of each, the mean period (max to max).
    An extreme at the first or last sample of the window is not a turning point
    (its leg may be cut off).
    h defaults to ``reversal_frac`` (0.2) of the robust range P95 - P5 of F in the
    window; oscillations smaller than h are noise, not stick-slip. Durations are
    resolved to the thermo output interval.

Energy balance
    ``energy_analysis(series)`` reads the columns of compute tribo/energy (c_en[1..10]
    by default) over the same steady window and gives the change of each term between
    the window's first and last row: the flows W_in (anchors' work), E_damp (removed by
    damping), Q_out (given to held atoms), the stored KE, U, U_spr, U_con, U_load, the
    viscous heating Q_visc (part of U), and the residual dE_bal = dKE + dU + dU_spr +
    dU_con + dU_load + dE_damp + dQ_out - dW_in, also relative to the largest flow.
    Extra cumulative columns (``parts``, e.g. the damping of each body f_dsl, f_dsb)
    are reported beside them as shares of W_in.

Fits
    ``linear_fit(x, y)``: least squares y = slope x + intercept, with r^2; the
    intercept is the extrapolation to x = 0 (the paper's N_am -> 0).
"""

import csv
import json
import math
import os
import re
import sys

import numpy as np

from .common import fmt_g

# Column names tried, in order, when the user names none (case-insensitive).
DEFAULT_COLUMNS = {
    "time": ["Time", "v_time", "v_t"],
    "step": ["Step"],
    "distance": ["v_distance", "v_dist", "distance"],
    "ffri": ["F_fri", "v_F_fri", "v_ffri", "v_Ffri", "v_fric", "c_fric[1]",
             "c_friction[1]", "c_tribo[1]"],
    "fnor": ["F_nor", "v_F_nor", "v_fnor", "v_Fnor", "c_fric[2]", "c_friction[2]",
             "c_tribo[2]"],
    "mu": ["mu", "v_mu", "v_mu_cof", "mu_cof", "c_fric[3]", "c_friction[3]",
           "c_tribo[3]"],
}
# a G_ij column: a name ending in G11, G_12, g33, G[2][3] after the start, _ or [, or
# in a capital G after a lower-case letter (v_mG11); not words like flag12
G_COLUMN_RE = re.compile(r"(?:(?:^|[_\[])[gG]|(?<=[a-z])G)_?\[?([1-3])\]?_?\[?([1-3])\]?$")

_NUM_RE = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^[-+]?(nan|inf)$", re.I)


class AnalysisError(ValueError):
    pass


def _isnum(tok):
    return bool(_NUM_RE.match(tok))


# ---------------------------------------------------------------------------- reading

def read_log(path):
    """All thermo tables of a LAMMPS log: list of {'columns': [...], 'data': ndarray}."""
    with open(path, errors="replace") as f:
        lines = f.read().splitlines()
    tables = []
    i, n = 0, len(lines)
    while i < n - 1:
        head = lines[i].split()
        nxt = lines[i + 1].split()
        if (len(head) >= 1 and len(nxt) == len(head) and not any(_isnum(t) for t in head)
                and all(_isnum(t) for t in nxt) and not lines[i].lstrip().startswith("#")):
            rows = []
            j = i + 1
            while j < n:
                tok = lines[j].split()
                if len(tok) == len(head) and all(_isnum(t) for t in tok):
                    rows.append([float(t) for t in tok])
                elif lines[j].startswith("WARNING"):
                    pass
                else:
                    break
                j += 1
            tables.append({"columns": head, "data": np.array(rows, dtype=float)})
            i = j
        else:
            i += 1
    return tables


def result_lines(path):
    """{name: value-string} from lines 'RESULT name value' in a log (last wins)."""
    out = {}
    with open(path, errors="replace") as f:
        for line in f:
            m = re.match(r"^RESULT\s+(\S+)\s*=?\s*(\S+)\s*$", line)
            if m:
                out[m.group(1)] = m.group(2)
    return out


def last_thermo_row(path):
    """{column: value} of the last row of the last thermo table of a log ({} if none)."""
    tables = [t for t in read_log(path) if len(t["data"])]
    if not tables:
        return {}
    t = tables[-1]
    return dict(zip(t["columns"], t["data"][-1].tolist()))


def is_csv(path):
    with open(path, errors="replace") as f:
        first = f.readline()
    return "," in first


def read_csv(path):
    """(columns, rows as list of dicts of strings) of a CSV file."""
    with open(path, newline="") as f:
        r = csv.DictReader(f)
        rows = [row for row in r]
        return list(r.fieldnames or []), rows


def _to_float(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return math.nan


def load_series(path, run="last"):
    """{column: ndarray} from a LAMMPS log or a CSV file.
    run (logs only): 'last' (the last run and the runs just before it with the same
    columns), 'all' (every table with the last table's columns), or an index (0-based,
    negative from the end) of one thermo table."""
    if is_csv(path):
        cols, rows = read_csv(path)
        return {c: np.array([_to_float(r.get(c)) for r in rows]) for c in cols}
    tables = [t for t in read_log(path) if len(t["data"])]
    if not tables:
        raise AnalysisError("%s: no thermo output found" % path)
    if run == "last" or run == "all":
        cols = tables[-1]["columns"]
        if run == "last":
            sel = []
            for t in reversed(tables):
                if t["columns"] != cols:
                    break
                sel.insert(0, t)
        else:
            sel = [t for t in tables if t["columns"] == cols]
    else:
        try:
            sel = [tables[int(run)]]
        except (IndexError, ValueError):
            raise AnalysisError("%s: run %r: the log has %d thermo tables" %
                                (path, run, len(tables)))
        cols = sel[0]["columns"]
    data = [sel[0]["data"]]
    for t in sel[1:]:
        d = t["data"]
        # a continued run repeats the previous run's last step as its first row
        if "Step" in cols and len(data[-1]) and len(d):
            k = cols.index("Step")
            if d[0, k] == data[-1][-1, k]:
                d = d[1:]
        data.append(d)
    arr = np.concatenate(data)
    return {c: arr[:, i] for i, c in enumerate(cols)}


def join_runs(parts, step="Step", time="Time"):
    """One series from the series of a run continued from restart files, in order. A
    continuation starts again at its restart file's step: its rows replace those of the
    earlier parts from that step on. LAMMPS starts the time again at 0 there; it is
    shifted to continue the earlier time (at the earlier part's row of that step, or
    extrapolated from its last two rows when the log stops before it). The columns are
    those all parts have (a part may print more, e.g. a progress variable). Cumulative
    columns such as compute tribo/energy's start again too: take their balance per
    part (asph-analyze energy)."""
    out = None
    for k, ser in enumerate(parts):
        if step not in ser:
            raise AnalysisError("joining runs needs a %s column (part %d)" % (step, k + 1))
        if out is None:
            out = {c: np.asarray(v, dtype=float) for c, v in ser.items()}
            continue
        out = {c: v for c, v in out.items() if c in ser}
        s0 = ser[step][0]
        keep = out[step] < s0
        if not keep.any():
            raise AnalysisError("part %d starts at step %g, before part %d's rows"
                                % (k + 1, s0, k))
        shift = 0.0
        if time in ser:
            t_old, s_old = out[time], out[step]
            at = np.nonzero(s_old == s0)[0]
            if len(at):
                shift = t_old[at[0]] - ser[time][0]
            else:
                kk = np.nonzero(keep)[0][-2:]
                rate = ((t_old[kk[-1]] - t_old[kk[0]]) / (s_old[kk[-1]] - s_old[kk[0]])
                        if len(kk) == 2 else 0.0)
                shift = t_old[kk[-1]] + rate * (s0 - s_old[kk[-1]]) - ser[time][0]
        for c in out:
            v = np.asarray(ser[c], dtype=float) + (shift if c == time else 0.0)
            out[c] = np.concatenate([out[c][keep], v])
    return out


def load_runs(paths, run="last"):
    """load_series of one file, or join_runs of several (a run and its continuations)."""
    if len(paths) == 1:
        return load_series(paths[0], run)
    return join_runs([load_series(p, run) for p in paths])


def find_column(series, name, kind):
    """The column called `name` (case-insensitive), or the first of DEFAULT_COLUMNS[kind]
    present; None if neither."""
    lower = {c.lower(): c for c in series}
    if name:
        c = lower.get(name.lower())
        if c is None:
            raise AnalysisError("no column %r (columns: %s)" % (name, ", ".join(series)))
        return c
    for cand in DEFAULT_COLUMNS.get(kind, []):
        if cand.lower() in lower:
            return lower[cand.lower()]
    return None


# ---------------------------------------------------------------------------- numbers

def sliding_distance(t, V, t0=None):
    t = np.asarray(t, dtype=float)
    t0 = t[0] if t0 is None else float(t0)
    return V * (t - t0)


def steady_mask(d, skip_distance=None, skip_fraction=0.2):
    """True in the steady window: d >= skip_distance, or d >= d0 + skip_fraction*(dmax-d0)."""
    d = np.asarray(d, dtype=float)
    if skip_distance is not None:
        start = float(skip_distance)
    else:
        if not 0 <= skip_fraction < 1:
            raise AnalysisError("skip_fraction %r: must be in [0, 1)" % (skip_fraction,))
        start = d.min() + skip_fraction * (d.max() - d.min())
    return d >= start - 1e-12 * max(1.0, abs(start)), start


def stats(x):
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    if len(x) == 0:
        return {"n": 0, "mean": math.nan, "min": math.nan, "max": math.nan,
                "std": math.nan}
    return {"n": int(len(x)), "mean": float(x.mean()), "min": float(x.min()),
            "max": float(x.max()), "std": float(x.std())}



LATTICE_PERIOD_UM = 0.7374     # |l_a|: one lattice spacing of sliding


def _uniform(d, y):
    """y(d) on a uniform grid of the median spacing of d: (grid, values)."""
    d = np.asarray(d, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(d) & np.isfinite(y)
    d, y = d[ok], y[ok]
    order = np.argsort(d, kind="stable")
    d, y = d[order], y[order]
    if len(d) < 8:
        raise AnalysisError("too few samples (%d) to find a period" % len(d))
    h = float(np.median(np.diff(d)))
    if not h > 0:
        raise AnalysisError("the sliding distance does not advance")
    grid = d[0] + h * np.arange(int(np.floor((d[-1] - d[0]) / h + 1e-9)) + 1)
    return grid, np.interp(grid, d, y)


def _peak(r, L):
    """Sub-sample position of the local maximum of r at index L (parabola)."""
    if 0 < L < len(r) - 1:
        den = r[L - 1] - 2 * r[L] + r[L + 1]
        if den < 0:
            return L + 0.5 * (r[L - 1] - r[L + 1]) / den
    return float(L)


def detect_period(d, y, min_periods=2, tol=0.02, min_corr=0.3):
    """The fundamental period of y(d) (units of d) from its autocorrelation.

    y is put on a uniform grid, its linear trend removed, and the unbiased
    autocorrelation r(L) computed for lags up to 1/min_periods of the series.
    Candidates are the local maxima of r after its first zero crossing; the period
    is the shortest candidate within tol of the highest one (so a signal of the
    lattice period a and a corrugation period 8a gives 8a unless the corrugation's
    share of the variance is small, below about tol/(1 - cos(2 pi/8))), refined by
    a parabola through the highest multiple of it that fits. A highest candidate
    below min_corr means there is no clear period (AnalysisError)."""
    grid, v = _uniform(d, y)
    h = grid[1] - grid[0]
    v = v - np.polyval(np.polyfit(grid, v, 1), grid)
    n = len(v)
    if not np.any(v != 0):
        raise AnalysisError("the signal is constant (no period)")
    f = np.fft.rfft(v, 2 * n)
    r = np.fft.irfft(f * np.conj(f))[:n] / (n - np.arange(n))
    r = r / r[0]
    lmax = int(n // max(1, min_periods))
    neg = np.flatnonzero(r[:lmax + 1] < 0)
    if len(neg) == 0:
        raise AnalysisError("no period found within 1/%d of the window (the "
                            "autocorrelation does not fall below 0)" % min_periods)
    cand = [L for L in range(int(neg[0]) + 1, min(lmax, n - 2) + 1)
            if r[L] > r[L - 1] and r[L] >= r[L + 1]]
    if not cand:
        raise AnalysisError("no period found within 1/%d of the window" % min_periods)
    best = max(r[L] for L in cand)
    if best < min_corr:
        raise AnalysisError("no clear period: the highest autocorrelation peak is %.2g"
                            % best)
    L0 = next(L for L in cand if r[L] >= best - tol)
    T = _peak(r, L0)
    # refine on the highest multiple of T that fits in the lags searched
    m = int(lmax // T)
    if m > 1:
        c = int(round(m * T))
        lo, hi = max(1, c - 3), min(n - 2, c + 3)
        Lm = lo + int(np.argmax(r[lo:hi + 1]))
        T = _peak(r, Lm) / m
    return _refine_period(grid - grid[0], v, float(T * h))


def _refine_period(x, v, T):
    """The period near T that a Fourier series of period T (harmonics up to the
    sampling's limit, at most 16) fits best to v(x), by golden-section search over
    +-1/4 of a period's drift across the series: the autocorrelation's peak is
    good to a fraction of a sample, energy differences need better."""
    h = x[1] - x[0]
    kmax = int(max(1, min(16, np.floor(T / (2.5 * h)))))

    def rss(P):
        w = 2 * np.pi * np.outer(x, np.arange(1, kmax + 1)) / P
        M = np.column_stack([np.ones_like(x), np.cos(w), np.sin(w)])
        c, *_ = np.linalg.lstsq(M, v, rcond=None)
        return float(np.sum((v - M @ c) ** 2))
    span = 0.25 * T * T / max(x[-1], T)
    a, b = T - span, T + span
    g = (math.sqrt(5) - 1) / 2
    c1, c2 = b - g * (b - a), a + g * (b - a)
    f1, f2 = rss(c1), rss(c2)
    for _ in range(40):
        if f1 < f2:
            b, c2, f2 = c2, c1, f1
            c1 = b - g * (b - a)
            f1 = rss(c1)
        else:
            a, c1, f1 = c1, c2, f2
            c2 = a + g * (b - a)
            f2 = rss(c2)
    return float(0.5 * (a + b))


def whole_period_window(start, end, period):
    """The last whole periods of [start, end]: (w0, w1, n) with w1 = end, n the
    largest number of periods that fit, w0 = end - n period."""
    if not period > 0:
        raise AnalysisError("period %r: must be > 0" % (period,))
    n = int(np.floor((end - start) / period + 1e-9))
    if n < 1:
        raise AnalysisError("the steady window (%.4g um) is shorter than one period "
                            "(%.4g um)" % (end - start, period))
    return end - n * period, end, n


def window_mean(d, y, w0, w1):
    """The mean of y(d) over [w0, w1]: trapezoidal integral (y interpolated at the
    ends) over the length, so a whole number of periods averages an oscillation out."""
    d = np.asarray(d, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(d) & np.isfinite(y)
    d, y = d[ok], y[ok]
    inside = (d > w0) & (d < w1)
    xs = np.concatenate([[w0], d[inside], [w1]])
    ys = np.concatenate([[np.interp(w0, d, y)], y[inside], [np.interp(w1, d, y)]])
    return float(np.sum(0.5 * (ys[1:] + ys[:-1]) * np.diff(xs)) / (w1 - w0))


def period_window(d, y, start, period, min_periods=2):
    """The whole-period window of the steady part d >= start of y(d). period: a
    length (um of sliding), 'lattice' (|l_a| = 0.7374 um) or 'auto' (detect_period
    on the steady part of y). Returns {period, source, n_periods, window}."""
    d = np.asarray(d, dtype=float)
    steady = d >= start - 1e-12 * max(1.0, abs(start))
    end = float(np.nanmax(d[steady]))
    if isinstance(period, str) and period == "auto":
        T, src = detect_period(d[steady], np.asarray(y)[steady], min_periods), "auto"
    elif isinstance(period, str) and period == "lattice":
        T, src = LATTICE_PERIOD_UM, "lattice"
    else:
        try:
            T, src = float(period), "given"
        except (TypeError, ValueError):
            raise AnalysisError("period %r: give auto, lattice or a length in um"
                                % (period,))
    w0, w1, n = whole_period_window(float(start), end, T)
    return {"period": T, "source": src, "n_periods": n, "window": [w0, w1]}


def turning_points(f, h):
    """Alternating extrema of f confirmed by a reversal of at least h (zigzag).
    Returns a list of (index, +1 for a maximum / -1 for a minimum)."""
    f = np.asarray(f, dtype=float)
    n = len(f)
    if n < 2 or not h > 0:
        return []
    pts = []
    imin = imax = 0
    trend = 0
    ext = 0
    for i in range(1, n):
        v = f[i]
        if trend == 0:
            if v > f[imax]:
                imax = i
            if v < f[imin]:
                imin = i
            if f[imax] - f[imin] >= h:
                if imin < imax:
                    pts.append((imin, -1))
                    trend, ext = 1, imax
                else:
                    pts.append((imax, 1))
                    trend, ext = -1, imin
        elif trend == 1:
            if v > f[ext]:
                ext = i
            elif f[ext] - v >= h:
                pts.append((ext, 1))
                trend, ext = -1, i
        else:
            if v < f[ext]:
                ext = i
            elif v - f[ext] >= h:
                pts.append((ext, -1))
                trend, ext = 1, i
    return pts


def stick_slip(t, f, reversal=None, reversal_frac=0.2):
    """Stick (F rising) and slip (F dropping) durations from F(t); see the module doc."""
    t = np.asarray(t, dtype=float)
    f = np.asarray(f, dtype=float)
    ok = np.isfinite(t) & np.isfinite(f)
    t, f = t[ok], f[ok]
    if reversal is None:
        if len(f) == 0:
            h = math.nan
        else:
            p5, p95 = np.percentile(f, [5, 95])
            h = reversal_frac * (p95 - p5)
    else:
        h = float(reversal)
    pts = turning_points(f, h) if h > 0 else []
    # an extreme at the window's edge may be a cut-off leg, not a turning point
    pts = [(i, k) for i, k in pts if 0 < i < len(f) - 1]
    stick, slip, periods = [], [], []
    for (i, ki), (j, kj) in zip(pts[:-1], pts[1:]):
        (stick if ki == -1 else slip).append(t[j] - t[i])
    maxima = [t[i] for i, k in pts if k == 1]
    periods = np.diff(maxima).tolist() if len(maxima) > 1 else []
    amp = [f[pts[k + 1][0]] - f[pts[k][0]] for k in range(len(pts) - 1)
           if pts[k][1] == -1]
    out = {"reversal": float(h), "n_stick": len(stick), "n_slip": len(slip),
           "stick_time": float(np.mean(stick)) if stick else math.nan,
           "slip_time": float(np.mean(slip)) if slip else math.nan,
           "period": float(np.mean(periods)) if periods else math.nan,
           "amplitude": float(np.mean(amp)) if amp else math.nan}
    out["ratio"] = (out["stick_time"] / out["slip_time"]
                    if stick and slip and out["slip_time"] > 0 else math.nan)
    return out


def friction_series(series, time=None, step=None, dt=None, ffri=None, fnor=None,
                    mu=None, distance=None, V=50.0, t0=None):
    """The arrays of one run: t, d (sliding distance), ffri, fnor, mu (None where the
    series has no such column; mu = ffri/fnor when there is no mu column), and the
    column names used."""
    c_t = find_column(series, time, "time")
    c_d = find_column(series, distance, "distance") if distance else None
    if c_d is None and c_t is not None:
        tt = series[c_t]
    elif c_d is None:
        c_s = find_column(series, step, "step")
        if c_s is None or dt is None:
            raise AnalysisError("no time: give a time column (--time), or a step column "
                                "and --dt (columns: %s)" % ", ".join(series))
        tt = series[c_s] * float(dt)
    else:
        tt = None
    c_f = find_column(series, ffri, "ffri")
    c_n = find_column(series, fnor, "fnor")
    c_m = find_column(series, mu, "mu")
    if c_m is None and (c_f is None or c_n is None):
        raise AnalysisError("no friction coefficient: give --mu, or --ffri and --fnor "
                            "(columns: %s)" % ", ".join(series))
    d = series[c_d] if c_d is not None else sliding_distance(tt, V, t0)
    if tt is None:
        tt = (d - d[0]) / V
    F = series[c_f] if c_f else None
    N = series[c_n] if c_n else None
    m = series[c_m] if c_m else F / N
    return {"t": tt, "d": d, "ffri": F, "fnor": N, "mu": m,
            "columns": {"time": c_t, "distance": c_d, "ffri": c_f, "fnor": c_n,
                        "mu": c_m or "ffri/fnor"}}


def friction_analysis(series, time=None, step=None, dt=None, ffri=None, fnor=None,
                      mu=None, distance=None, V=50.0, t0=None, skip_distance=None,
                      skip_fraction=0.2, reversal=None, reversal_frac=0.2,
                      period=None, period_from=None, min_periods=2):
    """Steady-state statistics and stick/slip of one run. `series`: {column: array}
    (load_series); column arguments name columns (None: DEFAULT_COLUMNS).
    period (None: off): 'auto', 'lattice' or a length in um: the statistics over
    the last whole periods of the steady window, the means as integrals over them
    (period_window; 'auto' detects the period from mu, or from column period_from)."""
    a = friction_series(series, time, step, dt, ffri, fnor, mu, distance, V, t0)
    d, F, N, m = a["d"], a["ffri"], a["fnor"], a["mu"]
    mask, start = steady_mask(d, skip_distance, skip_fraction)
    pw = None
    if period is not None:
        c_p = find_column(series, period_from, None) if period_from else None
        pw = period_window(d, series[c_p] if c_p else m, start, period, min_periods)
        pw["column"] = c_p or a["columns"]["mu"]
        w0, w1 = pw["window"]
        tol = 1e-9 * max(1.0, abs(w1))
        mask = (d >= w0 - tol) & (d <= w1 + tol)
    out = {"columns": a["columns"], "V": V, "n_samples": int(len(d)),
           "sliding_distance": float(np.nanmax(d) - np.nanmin(d)) if len(d) else 0.0,
           "steady_from_distance": float(start), "n_steady": int(mask.sum()),
           "mu": stats(m[mask])}
    if F is not None:
        out["ffri"] = stats(F[mask])
        out["stick_slip"] = stick_slip(a["t"][mask], F[mask], reversal, reversal_frac)
    if N is not None:
        out["fnor"] = stats(N[mask])
    if pw is not None:
        out["period"] = pw
        for k, y in (("mu", m), ("ffri", F), ("fnor", N)):
            if y is not None:
                out[k]["mean"] = window_mean(d, y, w0, w1)
    return out


ENERGY_TERMS = ["W_in", "E_damp", "Q_out", "KE", "U", "U_spr", "U_con", "U_load", "Q_visc",
                "E_bal"]


def energy_analysis(series, prefix="c_en", parts=(), time=None, distance=None, V=50.0,
                    t0=None, skip_distance=None, skip_fraction=0.2, period=None,
                    period_from=None, min_periods=2):
    """The energy balance of compute tribo/energy (columns prefix[1..10]) over the
    steady window: the change of every term, the residual and where W_in went.
    period (None: off): 'auto', 'lattice' or a length in um: over the last whole
    periods of the steady window instead ('auto' detects the period from U_con,
    prefix[7], or from column period_from): each term's change is then the
    difference of its means over the window's last and first periods, a change over
    (n - 1) periods with the swing averaged out at both ends rather than sampled,
    so at least two whole periods are needed."""
    lower = {c.lower(): c for c in series}
    cols = []
    for k in range(1, len(ENERGY_TERMS) + 1):
        c = lower.get(("%s[%d]" % (prefix, k)).lower())
        if c is None:
            raise AnalysisError("no column %s[%d] of compute tribo/energy (columns: %s)"
                                % (prefix, k, ", ".join(series)))
        cols.append(c)
    c_d = find_column(series, distance, "distance") if distance else None
    if c_d is not None:
        d = series[c_d]
    else:
        c_t = find_column(series, time, "time")
        if c_t is None:
            raise AnalysisError("no time column: give --time or --distance")
        d = sliding_distance(series[c_t], V, t0)
    mask, start = steady_mask(d, skip_distance, skip_fraction)
    idx = np.nonzero(mask)[0]
    if len(idx) < 2:
        raise AnalysisError("the steady window has fewer than 2 rows")
    i0, i1 = idx[0], idx[-1]

    def change(c):
        return float(series[c][i1] - series[c][i0])
    window = [float(d[i0]), float(d[i1])]
    pw = None
    if period is not None:
        c_p = find_column(series, period_from, None) if period_from else cols[6]
        pw = period_window(d, series[c_p], start, period, min_periods)
        pw["column"] = c_p
        window = pw["window"]
        T = pw["period"]
        if pw["n_periods"] < 2:
            raise AnalysisError("the energy balance over whole periods needs two of "
                                "them; the steady window holds one (%.4g um)" % T)

        def change(c):
            return (window_mean(d, series[c], window[1] - T, window[1])
                    - window_mean(d, series[c], window[0], window[0] + T))
    delta = {name: change(c) for name, c in zip(ENERGY_TERMS, cols)}
    flows = max(abs(delta["W_in"]), abs(delta["E_damp"]), abs(delta["Q_out"]))
    out = {"window": window, "delta": delta,
           "residual": delta["E_bal"],
           "relative_residual": delta["E_bal"] / flows if flows > 0 else math.nan,
           "largest_flow": flows, "parts": {}}
    w = delta["W_in"]
    for p in parts:
        c = lower.get(p.lower())
        if c is None:
            raise AnalysisError("no column %r (columns: %s)" % (p, ", ".join(series)))
        out["parts"][c] = change(c)
    share = {}
    if w != 0:
        for k in ("E_damp", "Q_out", "KE", "U", "U_spr", "U_con", "U_load", "Q_visc"):
            share[k] = delta[k] / w
        for k, v in out["parts"].items():
            share[k] = v / w
    out["share_of_W_in"] = share
    if pw is not None:
        out["period"] = pw
    return out


def linear_fit(x, y):
    """Least squares y = slope x + intercept: dict slope, intercept, r2, n."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    if len(x) < 2 or np.ptp(x) == 0:
        raise AnalysisError("a linear fit needs at least 2 points with different x "
                            "(got %d)" % len(x))
    A = np.column_stack([x, np.ones_like(x)])
    (slope, icept), *_ = np.linalg.lstsq(A, y, rcond=None)
    res = y - (slope * x + icept)
    sst = float(((y - y.mean()) ** 2).sum())
    r2 = 1.0 - float((res ** 2).sum()) / sst if sst > 0 else 1.0
    return {"slope": float(slope), "intercept": float(icept), "r2": r2, "n": int(len(x)),
            "x_min": float(x.min()), "x_max": float(x.max())}


def sweep_points(path, x, y, status="ok", from_logs=False, **friction_kw):
    """(x, y) arrays from a sweep CSV: rows with the given status (None: all); y is a
    column, or with from_logs the steady mean mu computed from each row's `log`."""
    cols, rows = read_csv(path)
    for c in [x] + ([] if from_logs else [y]):
        if c not in cols:
            raise AnalysisError("%s: no column %r (columns: %s)" % (path, c,
                                                                   ", ".join(cols)))
    if status and "status" in cols:
        rows = [r for r in rows if r["status"] == status]
    xs = np.array([_to_float(r[x]) for r in rows])
    if from_logs:
        if "log" not in cols:
            raise AnalysisError("%s: no 'log' column to read the runs from" % path)
        base = os.path.dirname(os.path.abspath(path))
        ys = []
        for r in rows:
            lp = r["log"] if os.path.isabs(r["log"]) else os.path.join(base, r["log"])
            ys.append(friction_analysis(load_series(lp), **friction_kw)["mu"]["mean"])
        ys = np.array(ys)
    else:
        ys = np.array([_to_float(r[y]) for r in rows])
    return xs, ys


# ---------------------------------------------------------------------------- CLI

def _period_line(p):
    how = {"auto": "found from %s" % p["column"], "lattice": "the lattice spacing",
           "given": "given"}[p["source"]]
    return ("whole periods: %d x %s um (%s), window %s to %s um" % (
        p["n_periods"], fmt_g(p["period"]), how, fmt_g(p["window"][0]),
        fmt_g(p["window"][1])))


def _period_args(p, signal):
    p.add_argument("--period", metavar="auto|lattice|UM",
                   help="cut the steady window to its last whole periods of the "
                   "oscillation: auto (found from the autocorrelation of %s, or of "
                   "--period-from), lattice (|l_a| = 0.7374 um of sliding), or a length "
                   "in um (e.g. a corrugation's wavelength); default: off" % signal)
    p.add_argument("--period-from", metavar="COL",
                   help="column whose oscillation --period auto detects")


def _window_args(p, signal):
    """the steady window: the transient skipped, the log table, whole periods of `signal`"""
    g = p.add_mutually_exclusive_group()
    g.add_argument("--skip-distance", type=float,
                   help="transient: the first this many um of sliding")
    g.add_argument("--skip-fraction", type=float, default=0.2,
                   help="transient: this fraction of the sliding distance (default 0.2)")
    p.add_argument("--run", default="last",
                   help="log tables: last (default), all, or a table index")
    _period_args(p, signal)

def add_friction_args(p):
    """The column, sliding and window options of asph-analyze friction (also
    asph-plot's)."""
    p.add_argument("--time", help="time column (default: Time)")
    p.add_argument("--step", help="step column, with --dt when there is no time column")
    p.add_argument("--dt", type=float, help="time step, us (time = step * dt)")
    p.add_argument("--distance", help="sliding-distance column (instead of V * time)")
    p.add_argument("--ffri", help="friction-force column (default: the first present of "
                   + ", ".join(DEFAULT_COLUMNS["ffri"]) + ")")
    p.add_argument("--fnor", help="normal-force column (default: "
                   + ", ".join(DEFAULT_COLUMNS["fnor"]) + ")")
    p.add_argument("--mu", help="friction-coefficient column (default: "
                   + ", ".join(DEFAULT_COLUMNS["mu"]) + "; else ffri/fnor)")
    p.add_argument("-V", "--velocity", type=float, default=50.0, dest="V",
                   help="sliding speed, m/s = um/us (default 50)")
    p.add_argument("--t0", type=float, help="time sliding starts, us (default: first row)")
    g2 = p.add_mutually_exclusive_group()
    g2.add_argument("--reversal", type=float,
                    help="stick/slip reversal threshold h, force units")
    g2.add_argument("--reversal-frac", type=float, default=0.2,
                    help="h as a fraction of P95-P5 of F_fri in the window (default 0.2)")
    _window_args(p, "mu")


def friction_kwargs(a):
    """friction_analysis()'s keywords from the options of add_friction_args."""
    return dict(time=a.time, step=a.step, dt=a.dt, ffri=a.ffri, fnor=a.fnor, mu=a.mu,
                distance=a.distance, V=a.V, t0=a.t0, skip_distance=a.skip_distance,
                skip_fraction=a.skip_fraction, reversal=a.reversal,
                reversal_frac=a.reversal_frac, period=a.period,
                period_from=a.period_from)


def _parser():
    import argparse

    from . import add_version

    ap = argparse.ArgumentParser(
        prog="asph-analyze",
        description="Analyse friction runs: steady-state mu statistics and stick/slip "
        "from a LAMMPS log or CSV ('friction'); linear fits of a sweep's results "
        "against load, amplitude or wavelength ('fit'); the energy balance of compute "
        "tribo/energy ('energy').",
        epilog="Examples:\n  asph-analyze friction log.lammps --mu v_mu --ffri v_ffri "
        "--fnor v_fnor\n  asph-analyze friction run.csv --skip-distance 10\n"
        "  asph-analyze fit load.csv --x load --y mu_mean\n"
        "  asph-analyze fit amp.csv --x N_am --from-logs --mu v_mu\n"
        "  asph-analyze energy log.lammps --part f_dsl --part f_dsb\nSee doc/tools.md.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    add_version(ap)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("friction", help="mu mean/min/max in the steady window, stick/slip")
    p.add_argument("file", nargs="+",
                   help="LAMMPS log or CSV; several: a run and its continuations from "
                   "restart files, in order, joined by step")
    add_friction_args(p)
    p.add_argument("--json", action="store_true", help="print the results as JSON")
    e = sub.add_parser("energy", help="energy balance (compute tribo/energy) over the "
                       "steady window")
    e.add_argument("file", help="LAMMPS log or CSV")
    e.add_argument("--prefix", default="c_en",
                   help="columns PREFIX[1..10] of compute tribo/energy (default c_en)")
    e.add_argument("--part", action="append", default=[],
                   help="another cumulative energy column to report as a share of W_in "
                   "(e.g. f_dsl, f_dsb); repeatable")
    e.add_argument("--time", help="time column (default: Time)")
    e.add_argument("--distance", help="sliding-distance column (instead of V * time)")
    e.add_argument("-V", "--velocity", type=float, default=50.0, dest="V",
                   help="sliding speed, m/s = um/us (default 50)")
    e.add_argument("--t0", type=float, help="time sliding starts, us (default: first row)")
    _window_args(e, "U_con (PREFIX[7])")
    e.add_argument("--json", action="store_true", help="print the results as JSON")
    q = sub.add_parser("fit", help="linear fit y = slope x + intercept over a sweep CSV")
    q.add_argument("file", help="sweep CSV (asph-sweep) or any CSV")
    q.add_argument("--x", required=True, help="x column (e.g. load, N_am, N_wl)")
    q.add_argument("--y", default="mu_mean", help="y column (default mu_mean)")
    q.add_argument("--from-logs", action="store_true",
                   help="y = steady mean mu computed from each row's log (column 'log')")
    q.add_argument("--status", default="ok",
                   help="use rows with this status (default ok; '' for all)")
    q.add_argument("--at", type=float, nargs="*", default=[],
                   help="also evaluate the fit at these x")
    q.add_argument("--json", action="store_true", help="print the results as JSON")
    add_friction_args(q)
    return ap


def _friction_report(a, r):
    m = r["mu"]
    lines = ["%s: %d samples, sliding distance %s um; steady window from %s um "
             "(%d samples)" % (a.file, r["n_samples"], fmt_g(r["sliding_distance"]),
                               fmt_g(r["steady_from_distance"]), r["n_steady"])]
    if "period" in r:
        lines.append(_period_line(r["period"]))
    lines.append("mu (%s): mean %s  min %s  max %s  std %s" % (
        r["columns"]["mu"], fmt_g(m["mean"]), fmt_g(m["min"]), fmt_g(m["max"]),
        fmt_g(m["std"])))
    for k in ("ffri", "fnor"):
        if k in r:
            lines.append("%s (%s): mean %s  min %s  max %s" % (
                k, r["columns"][k], fmt_g(r[k]["mean"]), fmt_g(r[k]["min"]),
                fmt_g(r[k]["max"])))
    if "stick_slip" in r:
        s = r["stick_slip"]
        lines.append("stick-slip (h = %s): %d stick, %d slip; stick %s us, slip %s us, "
                     "stick/slip %s; period %s us, amplitude %s" % (
                         fmt_g(s["reversal"]), s["n_stick"], s["n_slip"],
                         fmt_g(s["stick_time"]), fmt_g(s["slip_time"]), fmt_g(s["ratio"]),
                         fmt_g(s["period"]), fmt_g(s["amplitude"])))
    return lines


def _energy_report(a, r):
    d = r["delta"]
    lines = ["%s: energy balance over %s to %s um of sliding" % (
        a.file, fmt_g(r["window"][0]), fmt_g(r["window"][1]))]
    if "period" in r:
        lines.append(_period_line(r["period"]))
    lines.append("in:      W_in %s (anchors' work)" % fmt_g(d["W_in"]))
    lines.append("out:     E_damp %s (damping)  Q_out %s (to held atoms)" % (
        fmt_g(d["E_damp"]), fmt_g(d["Q_out"])))
    lines.append("stored:  KE %s  U %s (viscous heating %s)  U_spr %s  U_con %s  "
                 "U_load %s" % tuple(fmt_g(d[k]) for k in
                                     ("KE", "U", "Q_visc", "U_spr", "U_con", "U_load")))
    for k, v in r["parts"].items():
        lines.append("part:    %s %s" % (k, fmt_g(v)))
    lines.append("residual %s = %s of the largest flow %s" % (
        fmt_g(r["residual"]), fmt_g(r["relative_residual"]), fmt_g(r["largest_flow"])))
    if r["share_of_W_in"]:
        lines.append("share of W_in: " + "  ".join(
            "%s %s" % (k, fmt_g(v)) for k, v in r["share_of_W_in"].items()))
    return lines


def _fit(a):
    kw = friction_kwargs(a) if a.from_logs else {}
    x, y = sweep_points(a.file, a.x, a.y, a.status or None, a.from_logs, **kw)
    r = linear_fit(x, y)
    r["x"], r["y"] = a.x, ("mu_mean(from logs)" if a.from_logs else a.y)
    r["points"] = [[float(u), float(v)] for u, v in zip(x, y)]
    r["at"] = {str(v): r["slope"] * v + r["intercept"] for v in a.at}
    return r


def _fit_report(a, r):
    lines = ["%s = %s * %s + %s   (r^2 = %s, %d points, %s in [%s, %s])" % (
        r["y"], fmt_g(r["slope"]), a.x, fmt_g(r["intercept"]), fmt_g(r["r2"]),
        r["n"], a.x, fmt_g(r["x_min"]), fmt_g(r["x_max"])),
        "extrapolated to %s = 0: %s" % (a.x, fmt_g(r["intercept"]))]
    lines += ["at %s = %s: %s" % (a.x, k, fmt_g(v)) for k, v in r["at"].items()]
    return lines


def main(argv=None):
    a = _parser().parse_args(argv)
    try:
        if a.cmd == "friction":
            r = friction_analysis(load_runs(a.file, a.run), **friction_kwargs(a))
            a.file = " + ".join(a.file)
            report = _friction_report
        elif a.cmd == "energy":
            r = energy_analysis(load_series(a.file, a.run), a.prefix, a.part, a.time,
                                a.distance, a.V, a.t0, a.skip_distance, a.skip_fraction,
                                a.period, a.period_from)
            report = _energy_report
        else:
            r = _fit(a)
            report = _fit_report
    except (AnalysisError, OSError) as e:
        print("asph-analyze: error: %s" % e, file=sys.stderr)
        return 2
    print(json.dumps(r, indent=1) if a.json else "\n".join(report(a, r)))
    return 0
