"""Nothing lost at a restart: a run continued from a periodic restart file (`restart N`,
written in the middle of a run) equals the run that did not stop, for a slider on a
substrate with everything on: pair_style hybrid/overlay asph + zero, fix asph, fix
tribo/spring (sliding), fix tribo/damp, fix tribo/contact, compute tribo/friction.

What "equal" means. Every LAMMPS `run` starts with a setup: fix asph evaluates the
rates of its first step from the state itself (with vest = v), not from the full-step
estimates that the previous step used. So the reference for a continuation from the
file written at step N is the run that started again at step N in the same process
(`run N` then `run M`): the two agree to 1e-10 relative (round-off of a different
atom order), read on 1, 2 or 4 ranks. The single uninterrupted `run N+M` differs from
both by the integrator's error (1.4e-8 relative in x, 1.4e-6 in v here), not by lost
state; `run M pre no` would continue it exactly but is not possible across processes.

The same stack with compute tribo/energy, written on 2 ranks and read on 1 and on 4:
the continuation equals the writing process' own (1e-10), and the uninterrupted run
within stated bounds (test_written_on_2_ranks_read_on_1_and_4).

The sweep runner's side (each point recorded when it finishes; killed and restarted,
only the points without a row run, so a point killed between its end and its row runs
again) is in unittest/tools/test_sweep.py: test_kill_and_resume_runs_each_point_once
and test_killed_at_known_points_every_point_exactly_once.

Catches: state that a restart file does not carry (the spring's sliding time, the
damping energy, pair settings, G and S), and fixes whose first step after a restart
differs from the first step of a new run in the same process."""

import json
import os
import re

import numpy as np
import pytest

from asph_testutil import LAMMPS_VERSION, run_python

SYSTEM = """units micro
atom_style asph
atom_modify map array
boundary p p f
comm_modify vel yes
lattice sc 1.0
region box block 0 4 0 4 -0.5 4.5
create_box 3 box
region rsub block 0 4 0 4 -0.1 1.1
region rbase block 0 4 0 4 -0.1 0.1
region rsl block 1 2.9 1 2.9 1.9 3.1
create_atoms 1 region rsub
create_atoms 2 region rsl
group base region rbase
set group base type 3
mass * 1.061
group sub type 1 3
group mobile type 1 2
group slider type 2
region top block INF INF INF INF 0.9 1.1
region bot block INF INF INF INF 1.9 2.1
group subtop region top
group bot0 region bot
group slbot intersect bot0 slider
asph_shape all 0.8 0.8 0.6 10 20 30 rho 1.061 u 1.0
pair_style hybrid/overlay asph shear 100 zero 1.5
pair_coeff * * zero
pair_coeff 1*3 1*3 asph 4.5
pair_coeff 2 2 asph 4.5
velocity mobile create 0.01 5 dist gaussian
timestep 0.002
"""

FIXES = """fix int mobile asph
fix spr slider tribo/spring 104 0.5 load 5
fix dmp slider tribo/damp 20 0.5 0 0
fix con slbot tribo/contact subtop 20.8 20.8 20.8 1.0428
compute fri slbot tribo/friction spr con
compute xu all property/atom xu yu zu
thermo_style custom step c_fri[1] c_fri[2] f_dmp f_spr[4] f_int[3]
thermo_modify format float %.17g
"""

SAVE = """
import json, numpy as np
from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR
def save(name):
    # by atom ID from every rank (gather_atoms); x unwrapped with the image flags
    # (LAMMPS' default 10 bits per dimension)
    out = {{}}
    x = np.array(lmp.gather_atoms("x", 1, 3)).reshape(-1, 3)
    img = np.array(lmp.gather_atoms("image", 0, 1), dtype=np.int64)
    lo, hi = lmp.extract_box()[:2]
    shift = np.stack([(img & 1023) - 512, (img >> 10 & 1023) - 512, (img >> 20) - 512], 1)
    out["xu"] = (x + shift * (np.array(hi) - np.array(lo))).tolist()
    for k, n in (("v", 3), ("rho", 1), ("esph", 1), ("smd_data_9", 9), ("smd_stress", 6)):
        out[k] = list(lmp.gather_atoms(k, 1, n))
    out["fri"] = np.array(lmp.numpy.extract_compute("fri", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)).tolist()
    if {energy}:
        out["en"] = np.array(lmp.numpy.extract_compute("en", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)).tolist()
    out["dmp"] = lmp.extract_fix("dmp", 0, 0)
    out["t"] = lmp.extract_fix("spr", 0, 1, 3)
    out["step"] = lmp.extract_global("ntimestep")
    if lmp.extract_setting("world_rank") == 0:
        json.dump(out, open(name, "w"))
import asphtribo
lmp = asphtribo.lammps(cmdargs=["-log", "none", "-nocite"])
"""

N, M = 30, 30


def run(code, cwd, np_=1, energy=False):
    p = run_python(SAVE.format(energy=energy) + code, cwd=cwd, timeout=300, np=np_)
    assert p.returncode == 0, p.out[-3000:]


def load(path):
    d = json.load(open(path))
    return {k: np.array(v) for k, v in d.items()}


def rel(a, b):
    return float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300))


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """A: one run of N + M steps on 1 rank writing periodic restart files (the
    continuation's file, at step N); C: the same, but a new run (a new run start) at
    step N in the same process"""
    d = str(tmp_path_factory.mktemp("restart"))
    run(f"""lmp.commands_string('''{SYSTEM}{FIXES}restart {N} r.*.restart
run {N + M}''')
save("a.json")
""", d)
    run(f"""lmp.commands_string('''{SYSTEM}{FIXES}run {N}
run {M}''')
save("c.json")
""", d)
    return d, load(d + "/a.json"), load(d + "/c.json")


# B on 1, 2 and 4 ranks: read the file written at step N (on 1 rank), re-specify the
# fixes (and the pair_coeff of pair_style hybrid/overlay, which LAMMPS does not store
# in restart files), go on
@pytest.mark.parametrize("np_", [1, 2, 4])
def test_continued_from_periodic_restart_equals_run_that_went_on(runs, np_):
    d, a, c = runs
    run(f"""lmp.commands_string('''read_restart r.{N}.restart
comm_modify vel yes
pair_coeff * * zero
pair_coeff 1*3 1*3 asph 4.5
pair_coeff 2 2 asph 4.5
{FIXES}
run {M}''')
save("b{np_}.json")
""", d, np_)
    b = load(d + f"/b{np_}.json")
    assert int(b["step"]) == int(c["step"]) == N + M
    assert np.abs(c["fri"]).max() > 0 and float(c["dmp"]) != 0 and np.abs(c["v"]).max() > 0
    worst = {}
    for k in ("xu", "v", "rho", "esph", "smd_data_9", "smd_stress", "fri", "dmp", "t"):
        worst[k] = rel(b[k], c[k])
        assert worst[k] < 1e-10, (k, worst[k])
    print(f"restart continuation on {np_} rank(s) vs new run start at the same step:", worst)
    # the uninterrupted run differs by the integrator's error only (doc/guarantees.md,
    # Not guaranteed: measured 1.4e-8 in x, 1.4e-6 in v, 1.4e-7 in rho)
    diff = {k: rel(a[k], b[k]) for k in ("xu", "v", "rho", "smd_data_9")}
    print(f"uninterrupted run vs continued on {np_} rank(s):", diff)
    assert diff["xu"] < 1e-7 and diff["v"] < 1e-5 and diff["rho"] < 1e-6
    assert diff["v"] > 1e-12    # (and it is not equal: the run start re-evaluates)
    assert abs(float(a["t"]) - float(b["t"])) < 1e-12


# ---------------------------------------------------------------- written on 2 ranks

# the whole sliding stack: fix asph, the three tribo fixes, both tribo computes
ENERGY = "compute en all tribo/energy spr con dmp int\n"


@pytest.fixture(scope="module")
def runs2(tmp_path_factory):
    """W: on 2 ranks, run N, write_restart, run M (the continuation in the writing
    process); U: on 2 ranks, the uninterrupted run N + M"""
    d = str(tmp_path_factory.mktemp("restart2"))
    run(f"""lmp.commands_string('''{SYSTEM}{FIXES}{ENERGY}run {N}
write_restart w.restart
run {M}''')
save("w.json")
""", d, 2, energy=True)
    run(f"""lmp.commands_string('''{SYSTEM}{FIXES}{ENERGY}run {N + M}''')
save("u.json")
""", d, 2, energy=True)
    return d, load(d + "/w.json"), load(d + "/u.json")


# Catches: state of any part of the stack that a restart file written on several
# ranks does not carry or carries only from rank 0 (per-atom fields of rank 1's
# atoms, the spring's sliding time and work, the damping energy, fix asph's heat
# out), and a reader whose result depends on how many ranks read the file.
@pytest.mark.parametrize("np_", [1, 4])
def test_written_on_2_ranks_read_on_1_and_4(runs2, np_):
    d, w, u = runs2
    run(f"""lmp.commands_string('''read_restart w.restart
comm_modify vel yes
pair_coeff * * zero
pair_coeff 1*3 1*3 asph 4.5
pair_coeff 2 2 asph 4.5
{FIXES}{ENERGY}run {M}''')
save("r{np_}.json")
""", d, np_, energy=True)
    r = load(d + f"/r{np_}.json")
    assert int(r["step"]) == int(w["step"]) == int(u["step"]) == N + M
    assert np.abs(w["fri"]).max() > 0 and np.abs(w["en"][:3]).min() > 0
    worst = {}
    for k in ("xu", "v", "rho", "esph", "smd_data_9", "smd_stress", "fri", "en", "dmp", "t"):
        worst[k] = rel(r[k], w[k])
        assert worst[k] < 1e-10, (k, worst[k])
    print(f"written on 2 ranks, read on {np_}, vs the writing process' continuation:", worst)
    # the uninterrupted run: the integrator's error of the second run start only
    diff = {k: rel(u[k], r[k]) for k in ("xu", "v", "rho", "fri", "en")}
    print(f"uninterrupted run vs read on {np_} rank(s):", diff)
    assert diff["xu"] < 1e-7 and diff["v"] < 1e-5 and diff["rho"] < 1e-6
    assert diff["fri"] < 1e-5 and diff["en"] < 1e-6
    assert diff["v"] > 1e-12
    assert abs(float(u["t"]) - float(r["t"])) < 1e-12


# ---------------------------------------------------------------- the earlier settings layout

FIXTURES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fixtures")
OLD = os.path.join(FIXTURES, "pair_settings_raw_2021.rst")
# the pair settings in fixtures/in.pair_settings_raw, which wrote the file, and the
# default each takes when it is left out (shear has none)
OLD_SETTINGS = {"alpha_W": ("0.12", None), "h_cr": ("1.5", None), "alpha_Pi": ("1.5", None),
                "beta_Pi": ("3.0", None), "eps": ("0.02", None), "shear": ("123.5", "123.5"),
                "eta_cut": ("3.1", None), "visc": ("paper", None), "precision": ("mixed", None)}
OLD_COEFFS = "pair_coeff 1 1 3.5\npair_coeff 1 2 3.0\npair_coeff 2 2 2.5\n"
# LAMMPS' own refusals of a restart file from another LAMMPS version
FOREIGN_RESTART = r"Restart file incompatible with current version|Invalid flag in .*restart file"


def test_reads_a_restart_file_of_the_earlier_settings_layout(tmp_path):
    """fixtures/pair_settings_raw_2021.rst holds the pair settings as the raw struct that
    write_restart wrote before the settings went field by field. Read now, each setting
    survives: a 3-step run from it equals, bit for bit, the run from the same file with
    the settings given again on a pair_style line, and differs from it when any single
    setting is left at its default (so every one of the nine is read and used). The
    file then written (the current layout) reads back to the same run.
    Catches: a reader that takes the old bytes for another layout, a setting dropped or
    shifted by one field, a writer whose file the reader does not take back."""
    save = """ids = np.array(lmp.numpy.extract_atom("id")).argsort()
out = {k: np.array(lmp.numpy.extract_atom(k))[ids].tolist()
       for k in ("x", "v", "rho", "esph", "smd_stress")}
"""

    def script(pair_line, path=OLD):
        return f"""import json
import numpy as np
lmp.commands_string('''read_restart {path}
comm_modify vel yes
{pair_line}
fix int all asph
timestep 0.002
run 3 post no''')
""" + save

    def settings(skip=None):
        words = [f"{k} {v}" for k, (v, d) in OLD_SETTINGS.items() if k != skip]
        if skip is not None and OLD_SETTINGS[skip][1] is not None:
            words.append(f"{skip} {OLD_SETTINGS[skip][1]}")
        return "pair_style asph " + " ".join(words) + "\n" + OLD_COEFFS

    cases = {"restart": "", "respecified": settings()}
    cases.update({f"default {k}": settings(k) for k, (v, d) in OLD_SETTINGS.items() if d is None})
    code = "import asphtribo\nresults = {}\n"
    for name, line in cases.items():
        code += ("lmp = asphtribo.lammps(cmdargs=['-log', 'none', '-screen', 'none', '-nocite'])\n"
                 + script(line) + f"results[{name!r}] = out\n"
                 + ("lmp.command('write_restart new.rst')\nlmp.command('run 3 post no')\n"
                    + save + "results['continued'] = out\n" if name == "restart" else "")
                 + "lmp.close()\n")
    code += ("lmp = asphtribo.lammps(cmdargs=['-log', 'none', '-screen', 'none', '-nocite'])\n"
             + script("", "new.rst") + "results['new file'] = out\nlmp.close()\n")
    code += "json.dump(results, open('old.json', 'w'))\n"
    p = run_python(code, cwd=str(tmp_path), timeout=300)
    if p.returncode != 0 and LAMMPS_VERSION != 20210929 and re.search(FOREIGN_RESTART, p.out):
        pytest.skip("the fixture is a LAMMPS 29 Sep 2021 restart file, which this LAMMPS "
                    f"({LAMMPS_VERSION}) does not read")
    assert p.returncode == 0, p.out[-3000:]
    res = {k: {q: np.array(a) for q, a in v.items()} for k, v in
           json.load(open(tmp_path / "old.json")).items()}
    ref = res["restart"]
    assert np.abs(ref["v"]).max() > 0 and np.abs(ref["smd_stress"]).max() > 0
    for q in ref:
        assert np.array_equal(res["respecified"][q], ref[q]), q
    for name in cases:
        if name.startswith("default"):
            change = max(float(np.abs(res[name][q] - ref[q]).max()) for q in ref)
            print(f"{name}: largest change {change:.3g}")
            assert change > 0.0, f"{name}: the run does not depend on the setting"
    # the file written after reading the old one, read again: 3 more steps equal those of
    # the process that wrote it (a new run start in both; round-off of the atom order)
    for q in ref:
        d = np.abs(res["new file"][q] - res["continued"][q]).max()
        assert d <= 1e-10 * np.abs(res["continued"][q]).max(), (q, d)
