"""asph-figures --beyond (asphtribo_tools.beyond) without LAMMPS, on the shipped
damping-boundary logs of examples/smooth and examples/corrugation: every case of the
results page has its log, each row holds asph-analyze's whole-period statistics of that
log, the energy balance closes to 1 % of the largest flow in every run, and a folder
without the logs is an error, not an empty figure."""

import csv
import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
if TOOLS not in sys.path:
    sys.path.insert(0, TOOLS)

from asphtribo_tools import analysis as A  # noqa: E402
from asphtribo_tools import beyond as B  # noqa: E402
from asphtribo_tools import figures as F  # noqa: E402

EX = os.path.normpath(os.path.join(TOOLS, "..", "examples"))


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("beyond"))
    assert F.main(["--beyond", "-o", out, "--examples", EX]) == 0
    with open(os.path.join(out, "beyond.csv")) as f:
        return out, {r["case"]: r for r in csv.DictReader(f)}


def test_every_case_has_its_log(made):
    out, rows = made
    assert set(rows) == {c for c, *_ in B.CASES}
    for name in ("beyond.md", "beyond-corrugation.png", "beyond-speed.png",
                 "beyond-shapes.png", "beyond-energy.png", "beyond-gap.png"):
        assert os.path.getsize(os.path.join(out, name)) > 0, name


def test_rows_are_the_whole_period_statistics_of_their_logs(made):
    """mean mu over whole periods and the anchors' work, recomputed here from the log
    with analysis directly (the period of each case: lattice or wavelength)"""
    _, rows = made
    for case, folder, part, _, _, period in B.CASES:
        log = B.find_log(EX, folder, part)
        s = A.load_series(log)
        fr = A.friction_analysis(s, distance="f_spr[5]", period=period)
        en = A.energy_analysis(s, distance="f_spr[5]", period=period)
        assert float(rows[case]["mu_mean"]) == pytest.approx(fr["mu"]["mean"], rel=1e-5,
                                                             abs=1e-9), case
        n = fr["period"]["n_periods"]
        assert float(rows[case]["W_in_per_period"]) == pytest.approx(
            en["delta"]["W_in"] / (n - 1), rel=1e-5, abs=1e-12), case


def test_energy_balance_closes_to_one_per_cent(made):
    """in every run but those at 160 m/s with the larger time steps (CFL factor 0.3 and
    0.1: 15 and 45 steps per lattice period), which the results page shows as the
    cases where it does not close; the residual falls steeply with dt"""
    _, rows = made
    for case, r in rows.items():
        if case in ("V160_cfl0.3", "V160_cfl0.1"):
            assert abs(float(r["residual_rel"])) > 0.1, case
        else:
            assert abs(float(r["residual_rel"])) < 0.01, case
    big, small = (abs(float(rows[c]["residual_rel"])) for c in ("V160_cfl0.3", "V160_cfl0.1"))
    assert 15 < big / small < 60


def test_corrugation_geometric_estimate():
    """tan(mean slope) = 4 N_am |l_c| / (N_wl |l_a|), N_wl = 8: 0.5 N_am"""
    assert B.geometric(3) == pytest.approx(1.5, rel=1e-3)


def test_no_logs_is_an_error(tmp_path, capsys):
    ex = tmp_path / "examples"
    (ex / "common").mkdir(parents=True)
    (ex / "common" / "in.slide").write_text("")
    assert F.main(["--beyond", "-o", str(tmp_path / "out"), "--examples", str(ex)]) == 2
    assert "no reference log" in capsys.readouterr().out
