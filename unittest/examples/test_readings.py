"""The readings of examples/common (in.slide, in.resume) on examples/smooth's small
system: the preset paper-numbers reproduces its reference log and the paper's smooth
contact numbers; the switches do what their documentation says; a run continued from
a restart file (also one written inside the start-up) follows the uninterrupted run.

Run it alone with
    PYTHONPATH=build/python:tools:unittest ASPHTRIBO_LMP_ASPH=build/lmp_asph \\
        python3 -m pytest -q unittest/examples/test_readings.py
"""

import os
import re
import shutil
import sys

import numpy as np
import pytest

from asph_testutil import SOURCE, assert_thermo_close, isa_params, run_smooth_example

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = SOURCE or os.path.dirname(os.path.dirname(HERE))
EX = os.path.join(SRC, "examples")
POT = os.path.join(SRC, "potentials", "SiO2_alpha.asph")
REFLOG = os.path.join(EX, "smooth", "log.16Dec26.smooth-paper-numbers-284.g++.2")
PAPER = {"mean": 0.1376, "min": 0.1228, "max": 0.1634}
sys.path.insert(0, os.path.join(SRC, "tools"))
from asphtribo_tools.analysis import friction_analysis, load_series  # noqa: E402


def slide(tmp, name, *args, np_=2, inp="in.smooth", env=None):
    """Run examples/smooth's input (or ../common/in.resume) in tmp/name; the log."""
    return run_smooth_example(os.path.join(tmp, name), args, np=np_, inp=inp, env=env)


def tables(log):
    from asphtribo_tools.analysis import read_log
    return [t for t in read_log(log) if len(t["data"])]


# ------------------------------------------------------------ the preset paper-numbers

@pytest.fixture(scope="module")
def preset(tmp_path_factory):
    return slide(str(tmp_path_factory.mktemp("pn")), "pn", "reading", "paper-numbers",
                 "load", 284, "slide", 0.1, "rsteps", 0)


def test_preset_matches_its_reference_log(preset):
    """The preset's statistics as in the reference log (2 ranks): mean, min, max of mu
    to 1e-4 relative, F_nor to 1e-6, stick/slip to 0.05. Catches any change of the
    preset's physics or of its start-up."""
    got, want = friction_analysis(load_series(preset)), friction_analysis(load_series(REFLOG))
    for k in ("mean", "min", "max"):
        assert got["mu"][k] == pytest.approx(want["mu"][k], rel=1e-4), k
    assert got["fnor"]["mean"] == pytest.approx(want["fnor"]["mean"], rel=1e-6)
    assert got["stick_slip"]["ratio"] == pytest.approx(want["stick_slip"]["ratio"], abs=0.05)


# the preset's constants (examples/common/README.md): PT and contact springs K = K_x,
# damping gamma_dis, speed V, contact cutoff, the start-up's CFL factor
K, KX, GAMMA, V, RCUT = 20.8, 20.8, 1000.0, 50.0, 1.0428


def contact_geometry(path, t_slider=5, t_sub=2):
    """From a data file: F_nor of eq. 19 at the built positions over the slider's
    contact layer (type t_slider) against the substrate's (t_sub), summed pair by pair
    in numpy (periodic in x, y), N_f, and the gap |l_c| between the two layers."""
    lines = open(path).read().splitlines()
    box = {w[2][0]: float(w[1]) - float(w[0]) for w in map(str.split, lines[:12])
           if len(w) == 4 and w[2].endswith("lo")}
    i = lines.index("Atoms # asph") + 2
    rows = []
    while i < len(lines) and lines[i].strip():
        rows.append(lines[i].split())
        i += 1
    typ = np.array([int(r[1]) for r in rows])
    x = np.array([[float(v) for v in r[4:7]] for r in rows])
    a, b = x[typ == t_slider], x[typ == t_sub]
    d = a[:, None, :] - b[None, :, :]
    L = np.array([box["x"], box["y"]])
    d[..., :2] -= L * np.round(d[..., :2] / L)
    r = np.linalg.norm(d, axis=2)
    on = r < RCUT
    fz = (KX * (RCUT - r[on]) * d[..., 2][on] / r[on]).sum()
    return fz, len(a), a[:, 2].min() - b[:, 2].max()


def sliding_table(log):
    """the sliding stage after the start-up (the last table) and the start-up's first
    row, as dicts of columns"""
    t = tables(log)
    first = dict(zip(t[-3]["columns"], t[-3]["data"].T))
    last = dict(zip(t[-1]["columns"], t[-1]["data"].T))
    return first, last


def test_preset_against_the_spring_lag_and_overlap_arithmetic(preset):
    """Independent of any earlier log (doc/results.md, "What that mu measures"):
    - F_nor at t = 0 is eq. 19 at the built positions, summed in numpy from the data
      file (to 1e-8), about N_f K_x (r_cut - |l_c|) (the diagonal pairs add 0.01 %);
    - F_fri in the steady window is the springs' pull on the contact layer, N_f K d,
      with the lag d = V dt/(1 - exp(-gamma dt)) that tribo/damp integrate exact
      leaves at the start-up's time step: mean within 1 %, positive throughout;
    - mu = F_fri/F_nor row by row, and its mean is N_f K d over the mean F_nor (1 %);
      F_nor grows from its t = 0 value as the slider settles.
    Catches: a sign flip or a factor in F_fri, F_nor or mu, a lag that is not the
    exact damping's, a contact force that is not eq. 19."""
    fz, nf, gap = contact_geometry(os.path.join(EX, "smooth", "smooth-small.data"))
    first, last = sliding_table(preset)
    assert first["Time"][0] == 0.0
    fnor0 = first["c_fric[2]"][0]
    assert fnor0 == pytest.approx(fz, rel=1e-8)
    assert fnor0 == pytest.approx(nf * KX * (RCUT - gap), rel=1e-3)
    dt = first["Dt"][0]                  # the start-up step (CFL 0.03)
    d = V * dt / (1 - np.exp(-GAMMA * dt))
    got = friction_analysis(load_series(preset))
    print(f"F_nor(0) {fnor0:.8g} (numpy {fz:.8g}); d = {d:.6g} um, N_f K d = {nf * K * d:.5g} "
          f"nN, mean F_fri {got['ffri']['mean']:.5g}, mean F_nor {got['fnor']['mean']:.5g}, "
          f"mean mu {got['mu']['mean']:.5g}")
    assert got["ffri"]["mean"] == pytest.approx(nf * K * d, rel=0.01)
    assert got["ffri"]["min"] > 0.8 * nf * K * d
    ffri, fnor, mu = last["c_fric[1]"], last["c_fric[2]"], last["c_fric[3]"]
    assert np.abs(mu - ffri / fnor).max() < 1e-8 * np.abs(mu).max()
    assert got["mu"]["mean"] == pytest.approx(nf * K * d / got["fnor"]["mean"], rel=0.01)
    assert fnor0 < got["fnor"]["min"]


@pytest.mark.parametrize("isa", isa_params(default_too=False))
def test_preset_reference_log_holds_on_every_loop(preset, isa, tmp_path):
    """The preset's start-up and first 0.015 us of sliding with each narrower vector
    loop the CPU has (-var isa; the default, widest one made the reference log):
    every thermo value of the default loop's run on this LAMMPS, row by row, to 1e-7
    relative (or 1e-7 of its column's scale near zero). Measured over the whole 0.1 us
    against the reference log: AVX2 and baseline reproduce the printed 10 digits of
    every column except Q_visc (1e-12 of the run's energies), and its statistics
    exactly. The log must name the loop (one the CPU lacks is an error)."""
    log = slide(str(tmp_path), isa, "reading", "paper-numbers", "load", 284, "slide", 0.02,
                "rsteps", 0, "isa", isa)
    assert set(re.findall(r"pair_style asph: vector loop: (\w+)", open(log).read())) == {isa}
    assert_thermo_close(tables(log), tables(preset))


def test_preset_reproduces_the_papers_smooth_contact(preset):
    """At the paper's load per particle (284 nN on 256 = 10 uN on 9000): mean, min and
    max of mu within 10 % of the paper's 0.1376, 0.1228, 0.1634, and stick longer than
    slip (the paper: 2.0)."""
    got = friction_analysis(load_series(preset))
    print({k: got["mu"][k] for k in PAPER}, got["stick_slip"]["ratio"])
    for k, v in PAPER.items():
        assert got["mu"][k] == pytest.approx(v, rel=0.10), k
    assert 1.5 < got["stick_slip"]["ratio"] < 3.0


# ------------------------------------------------------------ the switches

@pytest.fixture(scope="module")
def starts(tmp_path_factory):
    """Step 0 of the literal reading with each load mode (and a shifted slider)."""
    t = str(tmp_path_factory.mktemp("sw"))
    runs = {m: slide(t, m, "reading", "literal", "loadmode", m, "slide", 0.001, "rsteps", 0,
                     "every", 1, np_=1)
            for m in ("body", "anchor", "top", "none")}
    runs["dx"] = slide(t, "dx", "reading", "literal", "dx", 0.3687, "slide", 0.001,
                       "rsteps", 0, "every", 1, np_=1)
    return runs


def first_row(log):
    t = tables(log)[-1]
    return dict(zip(t["columns"], t["data"][0]))


def test_loadmode_anchor_pulls_the_load_through_the_springs(starts):
    """loadmode anchor: at t = 0 the springs pull the slider down by the load (c_fall[2]
    = spring z + contact z over the slider is the body-force run's less the load, and
    the springs' energy is N (load/N)^2/(2K)); body/top/none: the springs start unstretched."""
    body, anchor = first_row(starts["body"]), first_row(starts["anchor"])
    assert anchor["c_fall[2]"] - body["c_fall[2]"] == pytest.approx(-10000.0, rel=1e-9)
    assert anchor["c_en[6]"] == pytest.approx(256 * (10000.0 / 256) ** 2 / (2 * 104), rel=1e-9)
    for m in ("body", "top", "none"):
        assert first_row(starts[m])["c_en[6]"] == pytest.approx(0.0, abs=1e-9), m


def test_loadmode_top_and_none(starts):
    """top: the load acts on the slider's top layer through fix addforce, whose energy
    is in U_load, as the body force's is; none: no load energy at all."""
    txt = open(starts["top"]).read()
    assert "64 atoms in group slider_top" in txt
    top, body, none = (first_row(starts[m]) for m in ("top", "body", "none"))
    assert none["c_en[8]"] == 0.0
    assert top["c_en[8]"] != 0.0 and body["c_en[8]"] != 0.0
    # the same potential up to the constant of the load's height: -load * z_cm(top) vs
    # -load * z_cm(slider), which differ by load * (z_top - z_cm) = 10000 * 1.5 l_c
    assert top["c_en[8]"] - body["c_en[8]"] == pytest.approx(10000 * 1.5 * 0.7373, rel=1e-4)


def test_shift_moves_the_reference_positions_too(starts):
    """dx: the slider and its x0 move together, so the springs start unstretched;
    the contact force differs (another registry)."""
    dx, body = first_row(starts["dx"]), first_row(starts["body"])
    assert dx["c_en[6]"] == pytest.approx(0.0, abs=1e-9)
    assert dx["c_fric[2]"] != pytest.approx(body["c_fric[2]"], rel=1e-3)


def test_precision_switch_reaches_the_pair_style(starts, tmp_path):
    """-var precision mixed: pair asph runs in mixed (its own log line, not the echo of
    the command), and after the first steps the forces over the slider agree with
    double's to 1e-6 of F_nor and the internal energy U (c_en[5], the pair's work on
    the slider's strain) to 1e-5 of itself, without being the same number."""
    mixed = slide(str(tmp_path), "mixed", "reading", "literal", "precision", "mixed",
                  "slide", 0.001, "rsteps", 0, "every", 1, np_=1)
    line = re.compile(r"pair_style asph: vector loop: \w+, precision (\w+)")
    assert set(line.findall(open(mixed).read())) == {"mixed"}
    assert set(line.findall(open(starts["body"]).read())) == {"double"}
    m, d = tables(mixed)[-1], tables(starts["body"])[-1]
    assert m["columns"] == d["columns"] and len(m["data"]) == len(d["data"])
    rm, rd = dict(zip(m["columns"], m["data"][-1])), dict(zip(d["columns"], d["data"][-1]))
    print({k: (rd[k], rm[k] - rd[k]) for k in rd})
    for k in ("c_fric[1]", "c_fric[2]", "c_fall[1]", "c_fall[2]"):
        assert abs(rm[k] - rd[k]) < 1e-6 * abs(rd["c_fric[2]"]), k
    assert rd["c_en[5]"] > 0 and rm["c_en[5]"] != rd["c_en[5]"]
    assert rm["c_en[5]"] == pytest.approx(rd["c_en[5]"], rel=1e-5)


def test_literal_mu_scales_with_K_over_Kc(tmp_path):
    """The spring-lag reading: mu = (K/K_x) d/(r_cut - r), so the printed K = 5 K_x gives
    5 times the mu of K = K_x, over the same 2 um (within 10 %)."""
    a = slide(str(tmp_path), "K104", "reading", "literal", "slide", 0.04, "rsteps", 0)
    b = slide(str(tmp_path), "K21", "reading", "literal", "K", 20.8, "slide", 0.04,
              "rsteps", 0)
    ma = friction_analysis(load_series(a))["mu"]["mean"]
    mb = friction_analysis(load_series(b))["mu"]["mean"]
    print(ma, mb, ma / mb)
    assert ma / mb == pytest.approx(5.0, rel=0.10)


# ------------------------------------------------------------ in.resume

def test_resume_follows_the_uninterrupted_run(tmp_path):
    """paper-numbers for 0.02 us with restart files every 50 steps (the start-up takes
    163 steps), continued from step 100 (inside the start-up) and from step 200: the
    last row equals the uninterrupted run's to 1e-6 relative (the rates are recomputed
    at the continuation, so not bit for bit)."""
    t = str(tmp_path)
    full = slide(t, "full", "reading", "paper-numbers", "slide", 0.02, "rsteps", 50,
                 "rname", "r", "every", 1)
    d = os.path.dirname(full)
    want = tables(full)[-1]
    for step in (100, 200):
        shutil.copy(os.path.join(d, "r.%d.restart" % step), os.path.join(t, "r%d" % step))
        log = slide(t, "res%d" % step, "reading", "paper-numbers", "slide", 0.02, "rsteps", 0,
                    "every", 1, "restart", os.path.join(t, "r%d" % step),
                    inp=os.path.join(EX, "common", "in.resume"))
        got = tables(log)[-1]
        assert got["columns"] == want["columns"]
        g, w = got["data"][-1], want["data"][-1]
        cols = want["columns"]
        assert g[cols.index("Step")] == w[cols.index("Step")], step
        for c in ("c_fric[1]", "c_fric[2]", "c_fall[2]", "f_spr[5]", "c_en[1]", "c_en[2]"):
            k = cols.index(c)
            assert g[k] == pytest.approx(w[k], rel=1e-6), (step, c)
