"""examples/smooth at its default size (832 particles, 10 uN, G = (0.2, 0.2, 0.1),
0.4 us = 20 um of sliding; about 20 s on 2 cores) reproduces its reference log
examples/smooth/log.16Dec26.smooth.g++.2:

- the friction statistics of asph-analyze (steady-state mu mean, min, max, std;
  F_nor mean; stick/slip durations, their ratio, the stick-slip period and amplitude)
  to the tolerances in TOL below (2 % on extremes, std, amplitude, period; 0.1 %
  on F_nor; 2e-3 absolute on the mean mu, whose scale is the 0.054 amplitude; 0.1 on
  the stick/slip ratio): loose enough for another compiler or rank count, tight
  enough for a changed contact, spring, load, damping or start-up;
- the thermo values of every stage at a few steps, to round-off (rtol 1e-7): the run
  is on 2 MPI ranks, as the reference was.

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
import subprocess
import sys

import numpy as np
import pytest

from asph_testutil import PYTHON, SOURCE, clean_env, run_smooth_example

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = SOURCE or os.path.dirname(os.path.dirname(HERE))
EXAMPLE = os.path.join(SRC, "examples", "smooth")
REFLOG = os.path.join(EXAMPLE, "log.16Dec26.smooth.g++.2")
POT = os.path.join(SRC, "potentials", "SiO2_alpha.asph")
ANALYZE = os.path.join(SRC, "tools", "asph-analyze")
NP = 2

# asph-analyze statistic -> (rtol, atol)
TOL = {
    ("mu", "mean"): (0.0, 2e-3),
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


def test_friction_statistics_match_reference(run):
    got, want = analyze(run), analyze(REFLOG)
    assert got["n_steady"] == want["n_steady"]
    lines = []
    for (grp, key), (rtol, atol) in TOL.items():
        g, w = got[grp][key], want[grp][key]
        lines.append("%s %s: got %.6g, reference %.6g" % (grp, key, g, w))
        assert g == pytest.approx(w, rel=rtol, abs=atol), "\n".join(lines)
    assert got["stick_slip"]["n_stick"] >= want["stick_slip"]["n_stick"] - 1
    print("\n".join(lines))


def tables(path):
    sys.path.insert(0, os.path.join(SRC, "tools"))
    from asphtribo_tools.analysis import read_log
    return [t for t in read_log(path) if len(t["data"])]


def test_thermo_values_match_reference_to_roundoff(run):
    got, want = tables(run), tables(REFLOG)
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
