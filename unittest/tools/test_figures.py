"""asph-figures: the quick mode's smooth-contact figures (2a, 2b, 3a, 4b: two runs of
2.5 um on 2 ranks) hold the paper-numbers reading's numbers; every figure has its rows
in the summary; a second call reuses the logs; the sinusoidal figures say 'not
available' when examples/common has no contact-layer switch."""

import csv
import os
import shutil
import subprocess

import pytest

import asph_testutil as U

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = U.SOURCE or os.path.dirname(os.path.dirname(HERE))
TOOL = os.path.join(SRC, "tools", "asph-figures")
FIGS = ["2a", "2b", "3a", "3b", "4a", "4b", "5c", "5d"]


def figures(out, *args):
    env = U.clean_env()
    env["PYTHONPATH"] = os.pathsep.join([os.path.join(SRC, "tools")] + [
        d for d in env.get("PYTHONPATH", "").split(os.pathsep) if d])
    p = subprocess.run([U.PYTHON, TOOL, "--quick", "-o", str(out), "--lmp", U.LMP_ASPH,
                        "--mpirun", U.MPIEXEC + " --oversubscribe", *args],
                       capture_output=True, text=True, timeout=900, env=env)
    assert p.returncode == 0, p.stdout + p.stderr
    return p.stdout


def summary(out):
    with open(os.path.join(str(out), "summary.csv")) as f:
        return list(csv.DictReader(f))


def table(out, fig):
    with open(os.path.join(str(out), "fig%s.csv" % fig)) as f:
        return list(csv.DictReader(f))


def ours(rows, fig, start):
    r = [r for r in rows if r["figure"] == fig and r["quantity"].startswith(start)]
    assert len(r) == 1, (fig, start, rows)
    return r[0]


@pytest.fixture(scope="module")
def smooth(tmp_path_factory):
    out = tmp_path_factory.mktemp("fig")
    text = figures(out, "--only", "2a", "2b", "3a", "4b")
    return out, text


def test_smooth_figures_hold_the_readings_numbers(smooth):
    out, text = smooth
    rows = summary(out)
    assert {r["figure"] for r in rows} == set(FIGS)
    assert "| figure | quantity | paper | ours | within 10 % |" in text
    # 3a: the paper-numbers reading at the paper's load per particle (doc/results.md:
    # 0.1401 / 0.1255 / 0.1657 over 5 um; 2.5 um here)
    mean = float(ours(rows, "3a", "mu mean")["ours"])
    lo = float(ours(rows, "3a", "mu min")["ours"])
    hi = float(ours(rows, "3a", "mu max")["ours"])
    assert abs(mean - 0.1376) < 0.1 * 0.1376 and ours(rows, "3a", "mu mean")[
        "within_10_percent"] == "yes"
    assert 0.115 < lo < mean < hi < 0.175
    assert ours(rows, "3a", "mu mean")["paper"] == "0.1376"
    # 2a, 2b: the two shapes' curves coincide (doc/results.md: 3e-5 in mu)
    for fig, q in (("2a", "friction force"), ("2b", "normal force")):
        d = float(ours(rows, fig, q)["ours"])
        assert 0 <= d < 1e-3
    ss = float(ours(rows, "2a", "stick time")["ours"])
    assert 1.0 < ss < 3.0                       # stick longer than slip, as the paper's
    # 4b: the mean G_ij hardly change
    assert 0 <= float(ours(rows, "4b", "largest change")["ours"]) < 1e-5
    # figures not asked for are listed, marked as not run
    for fig in ("3b", "4a", "5c", "5d"):
        assert all(r["ours"].startswith("not run") for r in rows if r["figure"] == fig)
    for fig in ("2a", "2b", "3a", "4b"):
        png = os.path.join(str(out), "fig%s.png" % fig)
        assert os.path.getsize(png) > 5000
        with open(png, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    # the figure's table: both shapes, F_nor of the contact layer about 490 nN
    t = table(out, "2b")
    fn = [float(r["ours"]) for r in t if r["quantity"] == "normal force mean (nN)"]
    assert len(fn) == 2 and all(400 < v < 600 for v in fn)
    assert abs(fn[0] - fn[1]) < 1e-3 * fn[0]
    t = table(out, "3a")
    assert len([r for r in t if r["quantity"] == "mu mean"]) == 2


def test_second_call_reuses_the_logs(smooth):
    out, _ = smooth
    before = summary(out)
    text = figures(out, "--only", "2a", "2b", "3a", "4b")
    assert text.count("reused") == 2 and " ok in " not in text
    assert summary(out) == before


def test_sinusoidal_figures_not_available_without_the_layer_switch(tmp_path):
    ex = tmp_path / "examples"
    (ex / "common").mkdir(parents=True)
    (ex / "sinusoidal").mkdir()
    shutil.copy(os.path.join(SRC, "examples", "common", "in.slide"), ex / "common")
    with open(os.path.join(SRC, "examples", "common", "settings.in")) as f:
        lines = [l for l in f if l.split()[:2] != ["variable", "layer"]]
    (ex / "common" / "settings.in").write_text("".join(lines))
    for a, w in ((3, 6), (3, 12), (0, 12), (1, 12)):
        (ex / "sinusoidal" / ("sinusoidal-am%d-wl%d.data" % (a, w))).write_text("")
    out = tmp_path / "out"
    figures(out, "--only", "5c", "5d", "--examples", str(ex))
    rows = summary(out)
    for fig in ("5c", "5d"):
        r = [r for r in rows if r["figure"] == fig]
        assert r and all(x["ours"].startswith("not available") and "layer" in x["ours"]
                         and x["within_10_percent"] == "-" for x in r)
    assert not os.path.exists(os.path.join(str(out), "fig5c.png"))
