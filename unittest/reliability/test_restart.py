"""Nothing lost at a restart: a run continued from a periodic restart file (`restart N`,
written in the middle of a run) equals the run that did not stop, for a slider on a
substrate with everything on: pair_style hybrid/overlay asph + zero, fix asph, fix
tribo/spring (sliding), fix tribo/damp, fix tribo/contact, compute tribo/friction.

What "equal" means. Every LAMMPS `run` starts with a setup: fix asph evaluates the
rates of its first step from the state itself (with vest = v), not from the full-step
estimates that the previous step used. So the reference for a continuation from the
file written at step N is the run that started again at step N in the same process
(`run N` then `run M`): the two agree to 1e-10 relative (round-off of a different
atom order). The single uninterrupted `run N+M` differs from both by the
integrator's error (1e-6 relative here), not by lost state; `run M pre no` would
continue it exactly but is not possible across processes.

The sweep runner's side (each point recorded when it finishes; killed at random and
restarted, only the missing points run) is in unittest/tools/test_sweep.py:
test_kill_and_resume_runs_each_point_once and
test_killed_at_random_times_every_point_exactly_once.

Catches: state that a restart file does not carry (the spring's sliding time, the
damping energy, pair settings, G and S), and fixes whose first step after a restart
differs from the first step of a new run in the same process."""

import json

import numpy as np

from asph_testutil import run_python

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
from lammps import LMP_STYLE_ATOM, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, LMP_TYPE_VECTOR
def save(name):
    ids = np.array(lmp.numpy.extract_atom("id")).argsort()
    out = {{}}
    out["xu"] = np.array(lmp.numpy.extract_compute("xu", LMP_STYLE_ATOM, LMP_TYPE_ARRAY))[ids].tolist()
    for k in ("v", "rho", "esph", "smd_data_9", "smd_stress"):
        out[k] = np.array(lmp.numpy.extract_atom(k))[ids].tolist()
    out["fri"] = np.array(lmp.numpy.extract_compute("fri", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)).tolist()
    out["dmp"] = lmp.extract_fix("dmp", 0, 0)
    out["t"] = lmp.extract_fix("spr", 0, 1, 3)
    out["step"] = lmp.extract_global("ntimestep")
    json.dump(out, open(name, "w"))
import asphtribo
lmp = asphtribo.lammps(cmdargs=["-log", "none", "-nocite"])
"""

N, M = 30, 30


def run(code, cwd):
    p = run_python(SAVE.format() + code, cwd=cwd, timeout=300)
    assert p.returncode == 0, p.out[-3000:]


def load(path):
    d = json.load(open(path))
    return {k: np.array(v) for k, v in d.items()}


def rel(a, b):
    return float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300))


def test_continued_from_periodic_restart_equals_run_that_went_on(tmp_path):
    d = str(tmp_path)
    # A: one run of N + M steps writing periodic restart files (the continuation's file)
    run(f"""lmp.commands_string('''{SYSTEM}{FIXES}restart {N} r.*.restart
run {N + M}''')
save("a.json")
""", d)
    # C: the same, but a new run (a new run start) at step N in the same process
    run(f"""lmp.commands_string('''{SYSTEM}{FIXES}run {N}
run {M}''')
save("c.json")
""", d)
    # B: read the file written at step N, re-specify the fixes (and the pair_coeff of
    # pair_style hybrid/overlay, which LAMMPS does not store in restart files), go on
    run(f"""lmp.commands_string('''read_restart r.{N}.restart
comm_modify vel yes
pair_coeff * * zero
pair_coeff 1*3 1*3 asph 4.5
pair_coeff 2 2 asph 4.5
{FIXES}
run {M}''')
save("b.json")
""", d)
    a, b, c = load(d + "/a.json"), load(d + "/b.json"), load(d + "/c.json")
    assert int(b["step"]) == int(c["step"]) == N + M
    assert np.abs(c["fri"]).max() > 0 and float(c["dmp"]) != 0 and np.abs(c["v"]).max() > 0
    worst = {}
    for k in ("xu", "v", "rho", "esph", "smd_data_9", "smd_stress", "fri", "dmp", "t"):
        worst[k] = rel(b[k], c[k])
        assert worst[k] < 1e-10, (k, worst[k])
    print("restart continuation vs new run start at the same step:", worst)
    # the uninterrupted run differs by the integrator's error only
    diff = {k: rel(a[k], c[k]) for k in ("xu", "v", "rho", "smd_data_9")}
    print("uninterrupted run vs run restarted at step N:", diff)
    assert diff["xu"] < 1e-6 and diff["rho"] < 1e-4
    assert abs(float(a["t"]) - float(c["t"])) < 1e-12
