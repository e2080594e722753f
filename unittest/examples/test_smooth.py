"""examples/smooth at its default size (832 particles, 10 uN, G = (0.2, 0.2, 0.1),
0.4 us = 20 um of sliding; about 20 s on 2 cores) reproduces its reference log
examples/smooth/log.16Dec26.smooth.g++.2:

- the friction statistics of asph-analyze (steady-state mu mean, min, max, std;
  F_nor mean; stick/slip durations, their ratio, the stick-slip period and amplitude)
  to the tolerances in TOL below (2 % on extremes, std, amplitude, period; 0.1 %
  on F_nor; 1 % on the mean mu, so that its sign counts; 0.1 on the stick/slip
  ratio): loose enough for another compiler or rank count, tight enough for a
  changed contact, spring, load, damping or start-up, and for F_fri with the wrong
  sign (checked on the run's own series, flipped);
- the thermo values of every stage at a few steps, to round-off (rtol 1e-7): the run
  is on 2 MPI ranks, as the reference was;
- expectations that come from no log: F_nor over the contact layer the load's share
  N_f/N of its 64 of 256 particles, over the slider the load, F_fri oscillating about
  zero with the period of one lattice spacing of sliding (a/V);
- the first 0.05 us with each narrower vector loop the CPU has (AVX2, baseline):
  every thermo value of the default loop's run at 1e-7 (measured against the
  reference log: the printed 10 digits).

Checked against the other logs of examples/smooth: the run started from rest
(-var vstart 0) fails the statistics (mu mean 0.153 vs 0.00036) and the thermo check;
the other shape (-var G33 0.05), whose friction curves coincide with this one's to
2e-5 (as in the paper), passes the statistics and fails the thermo check.

Run it alone with
    PYTHONPATH=build/python:tools:unittest ASPHTRIBO_LMP_ASPH=build/lmp_asph \\
        python3 -m pytest -q unittest/examples/test_smooth.py
"""

import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest

from asph_testutil import (PYTHON, SOURCE, assert_thermo_close, clean_env, isa_params,
                           run_smooth_example)

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = SOURCE or os.path.dirname(os.path.dirname(HERE))
EXAMPLE = os.path.join(SRC, "examples", "smooth")
REFLOG = os.path.join(EXAMPLE, "log.16Dec26.smooth.g++.2")
POT = os.path.join(SRC, "potentials", "SiO2_alpha.asph")
ANALYZE = os.path.join(SRC, "tools", "asph-analyze")
NP = 2

# asph-analyze statistic -> (rtol, atol)
TOL = {
    ("mu", "mean"): (0.01, 0.0),
    ("mu", "min"): (0.02, 0.0),
    ("mu", "max"): (0.02, 0.0),
    ("mu", "std"): (0.02, 0.0),
    ("ffri", "min"): (0.02, 0.0),
    ("ffri", "max"): (0.02, 0.0),
    ("fnor", "mean"): (1e-3, 0.0),
    ("stick_slip", "period"): (0.02, 0.0),
    ("stick_slip", "amplitude"): (0.02, 0.0),
    ("stick_slip", "ratio"): (0.0, 0.1),
}


def analyze(log):
    env = clean_env()
    env["PYTHONPATH"] = os.path.join(SRC, "tools") + os.pathsep + env.get("PYTHONPATH", "")
    p = subprocess.run([PYTHON, ANALYZE, "friction", log, "--json"], capture_output=True,
                       text=True, env=env, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    return json.loads(p.stdout)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    if not os.path.exists(REFLOG):
        pytest.fail("reference log missing: " + REFLOG)
    return run_smooth_example(str(tmp_path_factory.mktemp("smooth")), np=NP, log="log.smooth")


def mismatches(got, want):
    """the statistics of TOL outside their tolerance"""
    return [(grp, key, got[grp][key], want[grp][key]) for (grp, key), (rtol, atol) in TOL.items()
            if got[grp][key] != pytest.approx(want[grp][key], rel=rtol, abs=atol)]


def test_friction_statistics_match_reference(run):
    got, want = analyze(run), analyze(REFLOG)
    assert got["n_steady"] == want["n_steady"]
    for (grp, key) in TOL:
        print("%s %s: got %.6g, reference %.6g" % (grp, key, got[grp][key], want[grp][key]))
    assert not mismatches(got, want)
    assert got["stick_slip"]["n_stick"] >= want["stick_slip"]["n_stick"] - 1


# Catches: statistics that cannot see the sign of F_fri (mean mu 3.6e-4 in a band of
# +-0.054): the run's own series with F_fri and mu flipped must fail them, on the mean
# and on the stick/slip ratio (the rising and falling flanks swap).
def test_flipped_friction_fails_the_statistics(run):
    from asphtribo_tools.analysis import friction_analysis, load_series
    series = load_series(run)
    flipped = {k: -np.asarray(v) if k in ("c_fric[1]", "c_fric[3]") else v
               for k, v in series.items()}
    got, bad = friction_analysis(series), friction_analysis(flipped)
    assert not mismatches(got, analyze(REFLOG))
    failed = {(grp, key) for grp, key, _, _ in mismatches(bad, analyze(REFLOG))}
    print("flipped F_fri fails:", sorted(failed))
    assert ("mu", "mean") in failed and ("stick_slip", "ratio") in failed


# Catches: F_nor that is not the load's share of the contact layer (a load on the
# wrong group, a sign flip), a load not carried by the slider, F_fri with a mean drag
# where the contact of two smooth elastic lattices is conservative (doc/results.md
# (1)), and an oscillation that is not the lattice's. Expected values from the
# example's settings and data file only: load 10 uN on N = 256 slider particles,
# N_f = 64 of them in the contact layer, lattice spacing a = L_x/16 = 0.7374 um,
# V = 50 um/us.
def test_friction_against_load_share_and_lattice_period(run):
    from asphtribo_tools.analysis import load_series
    text = open(run).read()
    load = float(re.search(r"fix\s+spr\s+slider\s+tribo/spring\s+\S+\s+\S+\s+load\s+(\S+)", text).group(1))
    n = int(re.search(r"(\d+) atoms in group slider\n", text).group(1))
    nf = int(re.search(r"(\d+) atoms in group slider_contact\n", text).group(1))
    lx = float(re.search(r"orthogonal box = \(\S+ \S+ \S+\) to \((\S+)", text).group(1))
    got = analyze(run)
    s = {k: np.asarray(v) for k, v in load_series(run).items()}
    steady = s["f_spr[5]"] >= 0.2 * s["f_spr[5]"].max()    # the last 80 % of the sliding
    print(f"F_nor {got['fnor']['mean']:.6g} (load share {load * nf / n:.6g}), over the slider "
          f"{s['c_fall[2]'][steady].mean():.6g} (load {load:.6g}); F_fri mean "
          f"{got['ffri']['mean']:.4g} in +-{got['ffri']['max']:.4g}; period "
          f"{got['stick_slip']['period']:.6g} us (a/V {lx / 16 / 50.0:.6g})")
    assert (load, n, nf) == (10000.0, 256, 64)
    assert got["fnor"]["mean"] == pytest.approx(load * nf / n, rel=0.02)
    assert s["c_fall[2]"][steady].mean() == pytest.approx(load, rel=0.01)
    assert abs(got["ffri"]["mean"]) < 0.01 * got["ffri"]["max"]
    assert got["ffri"]["min"] < -0.5 * got["ffri"]["max"] < 0
    assert got["stick_slip"]["period"] == pytest.approx(lx / 16 / 50.0, rel=0.01)


def tables(path):
    """The log's thermo tables without CPULeft (cpuremain: a time estimate, not a result,
    and not in reference logs written before it was a column)."""
    sys.path.insert(0, os.path.join(SRC, "tools"))
    from asphtribo_tools.analysis import read_log
    out = []
    for t in read_log(path):
        if len(t["data"]):
            keep = [k for k, c in enumerate(t["columns"]) if c != "CPULeft"]
            out.append({"columns": [t["columns"][k] for k in keep], "data": t["data"][:, keep]})
    return out


def test_thermo_values_match_reference_to_roundoff(run):
    got, want = tables(run), tables(REFLOG)
    # by column name: a column the reference lacks (a timing one such as CPULeft) is
    # left out
    got = [dict(t, columns=w["columns"], data=t["data"][:, [t["columns"].index(c)
                                                            for c in w["columns"]]])
           for t, w in zip(got, want)]
    assert [t["columns"] for t in got] == [t["columns"] for t in want]
    # each quantity's scale: its largest value in any stage of the reference run
    scale = {}
    for w in want:
        for c, m in zip(w["columns"], np.abs(w["data"]).max(axis=0)):
            scale[c] = max(scale.get(c, 0.0), m)
    for g, w in zip(got, want):
        assert g["data"].shape == w["data"].shape, g["columns"]
        rows = sorted(set([0, len(w["data"]) // 3, 2 * len(w["data"]) // 3,
                           len(w["data"]) - 1]))
        # round-off: 1e-7 relative, or 1e-7 of the quantity's scale for values near zero
        # (F_fri and mu at rest are ~1e-13 and ~1e-17, round-off of forces ~1e3 nN,
        # which another LAMMPS version, summing in another order, changes)
        atol = 1e-7 * np.array([scale[c] for c in w["columns"]])
        for r in rows:
            bad = np.abs(g["data"][r] - w["data"][r]) > 1e-7 * np.abs(w["data"][r]) + atol
            assert not bad.any(), "row %d of the table %s:\n got %s\nwant %s" % (
                r, " ".join(w["columns"]), g["data"][r], w["data"][r])


# Catches: a vector loop (AVX2, baseline) whose arithmetic differs from the default
# one by more than round-off, on the whole example: preparation, start of sliding,
# contact and springs. The first 0.05 us (163 steps) of sliding, each row against the
# row of the same step of the default loop's run on this LAMMPS (which matches the
# reference log, above; measured: AVX2 and baseline reproduce the reference's printed
# 10 digits).
@pytest.mark.parametrize("isa", isa_params(default_too=False))
def test_reference_holds_on_every_loop(run, isa, tmp_path):
    log = run_smooth_example(str(tmp_path), ("slide", 0.05, "rsteps", 0, "isa", isa), np=NP,
                             log="log.smooth")
    assert set(re.findall(r"pair_style asph: vector loop: (\w+)", open(log).read())) == {isa}
    assert_thermo_close(tables(log), tables(run))
