"""asph-figures' logic without LAMMPS, on the recorded logs of examples/: the full
mode's cases are given the shipped logs of the same runs (the readings study's
paper-numbers logs for the smooth contact, examples/orientations' for Fig. 4a,
examples/sinusoidal's band logs for Fig. 5: N_wl = 12 and others for 5c, N_wl = 40 for
5d), which the tool reuses as complete logs.
Checked: each figure's table holds the logs' statistics, the fits are the least-squares
lines, the coincidence and G-change ratios are those of the series, the summary's
"within 10 %" column follows its rule, the rows that miss point to their explanation,
every mu axis starts at 0, and a failing run's error reaches the summary."""

import csv
import math
import os
import shutil
import stat
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
if TOOLS not in sys.path:
    sys.path.insert(0, TOOLS)

from asphtribo_tools import analysis as A  # noqa: E402
from asphtribo_tools import figures as F  # noqa: E402

EX = os.path.normpath(os.path.join(TOOLS, "..", "examples"))
MU, FFRI, FNOR = "c_fric[3]", "c_fric[1]", "c_fric[2]"


def recorded_log(case):
    """The shipped log of the run `case` stands for."""
    v = case.var
    if case.example == "sinusoidal" and v["N_wl"] == 40:
        return os.path.join(EX, "sinusoidal", "log.25Dec26.sinusoidal-pn-band-am%d-wl40.g++.1"
                            % v["N_am"])
    if case.example == "sinusoidal":
        return os.path.join(EX, "sinusoidal", "log.20Dec26.sinusoidal-pn-band-am%d-wl%d.g++.2"
                            % (v["N_am"], v["N_wl"]))
    orient = (v["phi"], v["psi"], v["theta"])
    if orient != (0, 0, 0):
        return os.path.join(EX, "orientations", "log.13Dec26.orient_%d_%d_%d.g++.2" % orient)
    if v.get("gmean"):
        return os.path.join(EX, "readings", "logs",
                            "log.paper-numbers" if v["G33"] == 0.1 else "log.pn-G0.05")
    return os.path.join(EX, "readings", "logs", "log.load-pn-%d" % v["load"])


@pytest.fixture(scope="module")
def figs():
    """{figure: [cases]} of the full mode, each case with its recorded log."""
    plan = F.plan("full", F.FIGURES, EX)
    for cases in plan.values():
        for c in cases:
            c.log, c.status = recorded_log(c), "reused"
    return plan


@pytest.fixture(scope="module")
def made(figs, tmp_path_factory):
    """Each figure's rows (Row objects) and its folder of PNG and CSV."""
    out = str(tmp_path_factory.mktemp("figs"))
    return {f: F.MAKERS[f](figs[f], out) for f in F.FIGURES}, out


def steady(log):
    return A.friction_analysis(A.load_series(log))


def table(out, fig):
    with open(os.path.join(out, "fig%s.csv" % fig)) as f:
        return list(csv.DictReader(f))


def row(rows, start):
    r = [r for r in rows if r.quantity.startswith(start)]
    assert len(r) == 1, (start, [r.quantity for r in rows])
    return r[0]


def spread(logs, col):
    """Largest difference of `col` between the runs, row by row, over the mean |col| of
    the first run's steady window."""
    arrs = [A.load_series(log)[col] for log in logs]
    n = min(len(a) for a in arrs)
    worst = max(max(a[i] for a in arrs) - min(a[i] for a in arrs) for i in range(n))
    key = {MU: "mu", FFRI: "ffri", FNOR: "fnor"}[col]
    return worst / abs(steady(logs[0])[key]["mean"])


def least_squares(x, y):
    slope, intercept = np.polyfit(x, y, 1)
    r2 = 1 - np.sum((y - (slope * x + intercept)) ** 2) / np.sum((y - np.mean(y)) ** 2)
    return slope, intercept, r2


def test_every_figure_has_its_cases(figs):
    n = {f: len(c) for f, c in figs.items()}
    assert n == {"2a": 2, "2b": 2, "3a": 2, "3b": 5, "4a": 6, "4b": 2, "5c": 5, "5d": 7}, n
    # Fig. 5d at the paper's wavelength, N_am = 0-9, the runs of the reference logs
    assert [(c.var["N_am"], c.var["N_wl"], c.var["slide"], c.var["precision"])
            for c in figs["5d"]] == [(a, 40, 0.06, "mixed") for a in (0, 1, 2, 3, 5, 7, 9)]
    for cases in figs.values():
        assert all(os.path.exists(c.log) for c in cases)


def test_tables_hold_the_logs_statistics(figs, made):
    rows, out = made
    for fig, key in (("3a", "mu"), ("2a", "ffri"), ("2b", "fnor")):
        t = table(out, fig)
        labels = [lab for lab in dict.fromkeys(r["case"] for r in t) if lab != "both"]
        assert len(labels) == len(figs[fig])
        for c, lab in zip(figs[fig], labels):      # the cases' rows, in the cases' order
            st = steady(c.log)[key]
            got = {r["quantity"].split()[-2 if key != "mu" else -1]: r["ours"] for r in t
                   if r["case"] == lab and r["quantity"].startswith(
                       ("mu", "friction", "normal"))}
            for k in ("mean", "min", "max"):
                assert got[k] == "%.6g" % st[k], (fig, c.name, k, got, st)
    t3a = table(out, "3a")
    assert [r["paper"] for r in t3a[:3]] == ["%.6g" % F.PAPER[k]
                                             for k in ("mu_mean", "mu_min", "mu_max")]
    m = steady(figs["3a"][0].log)["mu"]
    for k in ("mean", "min", "max"):
        assert row(rows["3a"], "mu %s" % k).ours == m[k]
    ratio = steady(figs["2a"][0].log)["stick_slip"]["ratio"]
    assert row(rows["2a"], "stick time / slip time").ours == ratio
    t5c = table(out, "5c")
    assert len(t5c) == 3 * len(figs["5c"]) + 1
    for c in figs["5c"]:
        mu = steady(c.log)["mu"]
        got = [r["ours"] for r in t5c if r["case"] == "N_am = 3, N_wl = %d" % c.var["N_wl"]]
        assert got == ["%.6g" % mu[k] for k in ("mean", "min", "max")]


def test_coincidence_and_g_change_are_those_of_the_series(figs, made):
    rows, out = made
    logs = [c.log for c in figs["2a"]]
    assert math.isclose(row(rows["2a"], "friction force").ours, spread(logs, FFRI),
                        rel_tol=1e-12)
    assert math.isclose(row(rows["2b"], "normal force").ours, spread(logs, FNOR),
                        rel_tol=1e-12)
    assert math.isclose(row(rows["4a"], "mu of 6 orientations").ours,
                        spread([c.log for c in figs["4a"]], MU), rel_tol=1e-12)
    both = [r for r in table(out, "2a") if r["case"] == "both"]
    assert both[0]["ours"] == "%.6g" % spread(logs, FFRI)
    worst, g11 = 0.0, None
    for c in figs["4b"]:
        s = A.load_series(c.log)
        g11 = s["c_gm[1]"][0] if g11 is None else g11
        for col in F.GCOLS:
            worst = max(worst, float(np.max(np.abs(s[col] - s[col][0]))))
    assert worst > 0
    assert math.isclose(row(rows["4b"], "largest change").ours, worst / g11, rel_tol=1e-12)


def test_fits_are_the_least_squares_lines(figs, made):
    rows, out = made
    x = np.array([5, 10, 20, 40, 80], float)          # the paper's loads of the cases
    assert [c.var["load"] for c in figs["3b"]] == [142, 284, 569, 1138, 2276]
    y = np.array([steady(c.log)["mu"]["mean"] for c in figs["3b"]])
    slope, intercept, r2 = least_squares(x, y)
    fit = {r["quantity"].split()[0]: float(r["ours"]) for r in table(out, "3b")
           if r["case"] == "fit"}
    assert math.isclose(fit["slope"], slope, rel_tol=1e-5)
    assert math.isclose(fit["intercept"], intercept, rel_tol=1e-5)
    assert math.isclose(fit["r^2"], r2, rel_tol=1e-5)
    assert math.isclose(row(rows["3b"], "change of mean mu").ours, y[-1] - y[0],
                        rel_tol=1e-12)
    assert row(rows["3b"], "mean mu at 5 uN").ours == y[0]

    am = np.array([c.var["N_am"] for c in figs["5d"]], float)
    assert am.tolist() == [0, 1, 2, 3, 5, 7, 9]
    y = np.array([steady(c.log)["mu"]["mean"] for c in figs["5d"]])
    slope, intercept, r2 = least_squares(am, y)
    assert math.isclose(row(rows["5d"], "slope").ours, slope, rel_tol=1e-9)
    assert math.isclose(row(rows["5d"], "mean mu against N_am").ours, intercept,
                        rel_tol=1e-9)
    assert math.isclose(row(rows["5d"], "r^2").ours, r2, rel_tol=1e-9)

    y = np.array([steady(c.log)["mu"]["mean"] for c in figs["5c"]])
    assert math.isclose(row(rows["5c"], "N_am = 3: mean mu").ours, np.mean(y), rel_tol=1e-12)
    assert math.isclose(row(rows["5c"], "N_am = 3: (max - min)").ours,
                        (y.max() - y.min()) / y.mean(), rel_tol=1e-12)


def expected_within(ours, paper):
    """The summary's rule: |ours - paper| <= 10 % of |paper|; a paper value '0 (...)'
    (curves coincide, change very little) is met by a relative difference <= 0.1."""
    if isinstance(ours, str) or ours is None or not math.isfinite(ours):
        return "-"
    if isinstance(paper, str):
        if not paper.startswith("0 "):
            return "-"
        paper = 0.0
    if paper == 0:
        return "yes" if abs(ours) <= 0.1 else "no"
    return "yes" if abs(ours - paper) <= 0.1 * abs(paper) else "no"


def test_within_10_percent_column(made):
    rows, _ = made
    seen = []
    for f in F.FIGURES:
        for r in rows[f]:
            cells = r.cells()
            assert cells[4] == expected_within(r.ours, r.paper), (f, r.quantity, cells)
            seen.append(cells[4])
    assert {"yes", "no", "-"} <= set(seen), seen     # the rows test every branch


def test_the_rows_that_miss_point_to_their_explanation(made):
    """The stick/slip ratio, the load trend and the 5d intercept carry the note that
    names the section of doc/results.md explaining them; that section exists; no
    other row has a note."""
    rows, _ = made
    noted = {(f, r.quantity.split(" (")[0].split(":")[0]) for f in F.FIGURES
             for r in rows[f] if r.cells()[5]}
    assert noted == {("2a", "stick time / slip time"), ("3b", "change of mean mu 5 -> 80 uN"),
                     ("5d", "mean mu against N_am")}, noted
    title = F.WHY.split(", ", 1)[1]
    with open(os.path.join(EX, "..", "doc", "results.md")) as f:
        assert ("## " + title + "\n") in f.read()


def test_every_mu_axis_starts_at_zero(figs, tmp_path, monkeypatch):
    """The figures whose y axis is mu (3a, 3b, 4a, 5c, 5d) start it at 0."""
    seen = {}
    real = F._save

    def keep(fig, path):
        seen[os.path.basename(path)] = [ax.get_ylim() for ax in fig.axes]
        real(fig, path)
    monkeypatch.setattr(F, "_save", keep)
    for f in ("3a", "3b", "4a", "5c", "5d"):
        F.MAKERS[f](figs[f], str(tmp_path))
    assert sorted(seen) == ["fig3a.png", "fig3b.png", "fig4a.png", "fig5c.png", "fig5d.png"]
    for name, lims in seen.items():
        assert lims[0][0] == 0 and lims[0][1] > 0, (name, lims)


@pytest.mark.parametrize("ours,paper,want", [
    (0.1376 * 1.099, 0.1376, "yes"), (0.1376 * 1.101, 0.1376, "no"),
    (0.1376 * 0.901, 0.1376, "yes"), (0.1376 * 0.899, 0.1376, "no"),
    (-0.139, -0.1387, "yes"), (0.139, -0.1387, "no"),
    (0.099, "0 (coincide)", "yes"), (0.101, "0 (very little)", "no"),
    (0.05, "-", "-"), (math.nan, 0.1376, "-"), ("not run", 0.1376, "-")])
def test_within_rule_at_its_edges(ours, paper, want):
    assert F.Row("x", "q", paper, ours).cells()[4] == want


def copy_logs(figs, rundir, skip=()):
    os.makedirs(rundir, exist_ok=True)
    for cases in figs.values():
        for c in cases:
            if c.name not in skip:
                shutil.copy(c.log, os.path.join(rundir, "log." + c.name))


def test_the_driver_reuses_complete_logs_and_writes_the_summary(figs, made, tmp_path):
    rows, _ = made
    out = str(tmp_path / "out")
    copy_logs(figs, os.path.join(out, "runs"))
    said = []
    got = F.make_figures("full", out, lmp=str(tmp_path / "no-lmp"), examples=EX,
                         say=said.append)
    assert [r for r in got if r[3].startswith(("not available", "not run"))] == []
    assert got == [r.cells() for f in F.FIGURES for r in rows[f]]
    with open(os.path.join(out, "summary.csv")) as f:
        assert list(csv.reader(f)) == [["figure", "quantity", "paper", "ours",
                                        "within_10_percent", "note"]] + got
    with open(os.path.join(out, "summary.md")) as f:
        md = f.read().splitlines()
    assert md[2] == "| figure | quantity | paper | ours | within 10 % | note |"
    assert md[4:] == ["| " + " | ".join(r) + " |" for r in got]
    with open(os.path.join(out, "runs.csv")) as f:
        runs = [r for r in csv.DictReader(f) if not r["case"].startswith("#")]
    names = {c.name for cases in figs.values() for c in cases}
    assert sorted(r["case"] for r in runs) == sorted(names)
    assert {r["status"] for r in runs} == {"reused"}, runs
    assert all(os.path.exists(os.path.join(out, "fig%s.png" % f)) for f in F.FIGURES)
    # --only: the other figures' rows keep the paper's numbers and say so
    only = F.make_figures("full", out, figures=["3b"], lmp=str(tmp_path / "no-lmp"),
                          examples=EX, say=said.append)
    assert [r for r in only if r[0] == "3b"] == [r for r in got if r[0] == "3b"]
    others = [r for r in only if r[0] != "3b"]
    assert others and all(r[3] == "not run (--only)" and r[4] == "-" for r in others)
    assert [r[2] for r in others if r[1] == "mu mean (G33 = 0.1)"] == ["0.1376"]


def test_a_failing_run_puts_its_error_line_in_the_summary(figs, tmp_path):
    """A stand-in for lmp_asph that writes a LAMMPS error into its log and fails: the
    figure it belongs to says 'not available' with that line; the others are made."""
    fake = tmp_path / "lmp_asph"
    fake.write_text('#!/bin/sh\nwhile [ $# -gt 0 ]; do [ "$1" = -log ] && log=$2; shift; '
                    'done\necho "LAMMPS (fake)" > "$log"\necho "ERROR: Unknown command: '
                    'fake (src/input.cpp:1)" >> "$log"\nexit 1\n')
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    out = str(tmp_path / "out")
    lost = figs["4a"][2]
    copy_logs(figs, os.path.join(out, "runs"), skip={lost.name})
    got = F.make_figures("full", out, figures=["4a", "5d"], np_=1, lmp=str(fake),
                         examples=EX, say=lambda m: None)
    r4a = [r for r in got if r[0] == "4a"]
    assert r4a and all(r[3] == "not available (ERROR: Unknown command: fake "
                       "(src/input.cpp:1))" for r in r4a), r4a
    assert all(not r[3].startswith("not") for r in got if r[0] == "5d")
    with open(os.path.join(out, "runs.csv")) as f:
        st = {r["case"]: r["status"] for r in csv.DictReader(f)}
    assert st[lost.name] == "failed" and list(st.values()).count("reused") == 5 + 7
