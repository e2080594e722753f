"""examples/python/load_sweep.py: a load sweep of the smooth contact through the lammps
Python module (asphtribo.load(lammps()), no subprocess), on 1 um of sliding per load.
Its printed numbers against expectations that do not come from the code:

* default reading (loaded equilibrium, slider started at V): the extra load is carried
  by the contact, so the whole slider's normal force grows by the load's increase; the
  contact layer's F_nor grows with it; mu oscillates about 0 (a conservative contact).
* paper-numbers (slider started at rest, K = K_x): each contact-layer particle lags its
  anchor by V/gamma, so F_fri = N_f K V/gamma = 64 x 20.8 nN/um x 0.05 um = 66.56 nN,
  and mu = F_fri/F_nor stays positive."""

import math
import os
import re
import subprocess

import pytest

from asph_testutil import PYTHON, SOURCE, clean_env

SCRIPT = os.path.join(SOURCE or os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), "examples", "python", "load_sweep.py")
COLUMNS = ["load_nN", "slider_F_nor", "F_nor_nN", "F_fri_nN", "mu_mean", "mu_min", "mu_max"]


def sweep(tmp_path, *args):
    logdir = str(tmp_path / "logs")
    p = subprocess.run([PYTHON, SCRIPT, "--slide", "0.02", "--logdir", logdir, *args],
                       cwd=str(tmp_path), capture_output=True, text=True, timeout=600,
                       env=clean_env())
    assert p.returncode == 0, p.stdout + p.stderr
    lines = p.stdout.splitlines()
    head = lines.index(next(l for l in lines if l.split()[:1] == ["load_nN"]))
    assert lines[head].split() == COLUMNS
    rows = []
    for l in lines[head + 1:]:
        if l.startswith("fit:"):
            break
        rows.append(dict(zip(COLUMNS, map(float, l.split()))))
    assert all(math.isfinite(v) for r in rows for v in r.values()), p.stdout
    return rows, p.stdout, logdir


@pytest.fixture(scope="module")
def default(tmp_path_factory):
    return sweep(tmp_path_factory.mktemp("default"), "--loads", "142", "2276")


def test_the_load_is_carried_by_the_contact(default):
    rows, out, _ = default
    assert [r["load_nN"] for r in rows] == [142, 2276]
    lo, hi = rows
    # d(slider normal force) = d(load), to the oscillation of 1 um of sliding
    assert hi["slider_F_nor"] - lo["slider_F_nor"] == pytest.approx(2276 - 142, rel=0.03), out
    assert hi["F_nor_nN"] > 3 * lo["F_nor_nN"] > 0, out


def test_default_reading_mu_is_about_zero(default):
    rows, out, _ = default
    for r in rows:
        assert abs(r["mu_mean"]) < 0.01 and r["mu_min"] < 0 < r["mu_max"], out
    assert "fit: mu = " in out


def test_the_styles_came_from_the_python_module(default):
    _, _, logdir = default
    logs = sorted(os.listdir(logdir))
    assert logs == ["log.load_142.lammps", "log.load_2276.lammps"]
    text = open(os.path.join(logdir, logs[0])).read()
    # the package's load line names how it was loaded: through the Python module
    assert re.search(r"^ASPH-TRIBO \S+ .*\bpython\b", text, re.M), text[:2000]


def test_paper_numbers_friction_is_the_spring_lag(tmp_path):
    rows, out, _ = sweep(tmp_path, "--reading", "paper-numbers", "--loads", "1138")
    (r,) = rows
    n_f, k, lag = 64, 20.8, 50 / 1000.0      # contact-layer particles, K = K_x, V/gamma
    assert r["F_fri_nN"] == pytest.approx(n_f * k * lag, rel=0.05), out
    assert r["mu_min"] > 0 and r["mu_mean"] == pytest.approx(r["F_fri_nN"] / r["F_nor_nN"],
                                                             rel=0.03), out
