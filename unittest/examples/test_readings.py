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

import pytest

from asph_testutil import SOURCE, run_smooth_example

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = SOURCE or os.path.dirname(os.path.dirname(HERE))
EX = os.path.join(SRC, "examples")
POT = os.path.join(SRC, "potentials", "SiO2_alpha.asph")
REFLOG = os.path.join(EX, "smooth", "log.16Dec26.smooth-paper-numbers-284.g++.2")
PAPER = {"mean": 0.1376, "min": 0.1228, "max": 0.1634}
sys.path.insert(0, os.path.join(SRC, "tools"))
from asphtribo_tools.analysis import friction_analysis, load_series  # noqa: E402


def slide(tmp, name, *args, np_=2, inp="in.smooth"):
    """Run examples/smooth's input (or ../common/in.resume) in tmp/name; the log."""
    return run_smooth_example(os.path.join(tmp, name), args, np=np_, inp=inp)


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
    line = re.compile(r"vector loop: \w+, precision (\w+)")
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
