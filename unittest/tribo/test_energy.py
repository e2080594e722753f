"""compute tribo/energy and the cumulative energies behind it (fix tribo/spring's
anchor work and load energy, fix tribo/damp's removed energy, fix asph's energy to
held atoms and viscous heating):

- the anchors' work equals an independent trapezoidal sum of V F_x over the steps;
- springs + load + anchors alone: the balance E_bal is constant to the integrator's
  error, which falls as dt^2;
- an ASPH block with a held layer: Q_out is the energy the held atoms' u would have
  taken, and E_bal closes only with it;
- a sliding run of the small system (reading paper-numbers) closes to < 1 % of the
  anchors' work over the steady window, and that work goes into the slider's damping;
- 1 and 2 MPI ranks give the same balance; a restart carries the cumulative terms;
- bad arguments give clear errors.
(The viscous heating rate is checked against the numpy pair sum in
physics/test_pair_reference.py.)"""

import json
import os
import subprocess

import numpy as np
import pytest
from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR

from asph_testutil import (PYTHON, SOURCE, block_script, clean_env, expect_error, free_block,
                           new_lammps, run_lmp, run_smooth_example)

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = SOURCE or os.path.dirname(os.path.dirname(HERE))
K, V, LOAD, GAMMA = 7.5, 2.0, 3.0, 0.5
NAMES = ["W_in", "E_damp", "Q_out", "KE", "U", "U_spr", "U_con", "U_load", "Q_visc", "E_bal"]


def energy(lmp, cid="en"):
    return dict(zip(NAMES, [lmp.extract_compute(cid, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)[k]
                            for k in range(10)]))


def spring_system(dt, damp=""):
    """8 atoms on PT springs (anchors at V), with a load, integrated by fix nve;
    no pair forces. Atom velocities start at random values."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=2, extra=f"""pair_style zero 1.0
pair_coeff * *
velocity all create 1.0 4 dist gaussian
fix nve all nve
fix s all tribo/spring {K} {V} load {LOAD}
{damp}
compute en all tribo/energy s {'d' if damp else ''}
thermo_style custom step c_en[10]
timestep {dt}
"""))
    return lmp


def test_anchor_work_is_the_trapezoid_of_V_Fx():
    """W_in = sum over steps of V dt (F_x(n) + F_x(n+1))/2, F_x the springs' total
    x-force, summed here in Python step by step. Catches: a rectangle rule, the work
    of the wrong component, a missing factor V, work counted in set-up calls."""
    dt = 0.01
    lmp = spring_system(dt)
    lmp.command("run 0")
    fx = lmp.extract_fix("s", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 0)
    w = 0.0
    for _ in range(60):
        lmp.command("run 1")
        fx1 = lmp.extract_fix("s", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 0)
        w += 0.5 * V * dt * (fx + fx1)
        fx = fx1
    got = lmp.extract_fix("s", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 5)
    assert abs(w) > 1.0
    assert got == pytest.approx(w, rel=1e-12)
    assert energy(lmp)["W_in"] == pytest.approx(w, rel=1e-12)
    # the load's potential: (load/N) sum z, z unwrapped (the box is periodic, 2 long)
    img = np.array(lmp.numpy.extract_atom("image")).astype(np.int64)
    z = np.array(lmp.numpy.extract_atom("x"))[:, 2] + 2.0 * (((img >> 20) & 1023) - 512)
    assert energy(lmp)["U_load"] == pytest.approx(LOAD / 8 * z.sum(), rel=1e-12)
    lmp.close()


def balance_drift(dt, T=2.0, damp=""):
    lmp = spring_system(dt, damp)
    lmp.command("run 0")
    e0 = energy(lmp)
    worst = 0.0
    for _ in range(20):
        lmp.command(f"run {int(round(T / dt / 20))}")
        worst = max(worst, abs(energy(lmp)["E_bal"] - e0["E_bal"]))
    e1 = energy(lmp)
    lmp.close()
    return worst, e1


def test_spring_balance_converges_as_dt_squared():
    """Springs, load and moving anchors: KE + U_spr + U_load - W_in is constant to the
    Verlet error, O(dt^2). Catches: an anchor work or a load energy of the wrong sign
    or size (the balance would drift by O(1), not O(dt^2))."""
    e1, end = balance_drift(0.02)
    e2, _ = balance_drift(0.01)
    print(f"worst |dE_bal|: {e1:.3g} (dt 0.02), {e2:.3g} (dt 0.01); W_in {end['W_in']:.4g}")
    assert abs(end["W_in"]) > 10.0
    assert e1 < 1e-2 * abs(end["W_in"])
    assert 3.0 < e1 / e2 < 5.0


@pytest.mark.parametrize("mode", ["exact", "force"])
def test_damping_closes_the_balance(mode):
    """With damping towards a velocity (the slider's V_dis = V), E_damp is what leaves;
    the balance still closes to a small fraction of it. Catches: E_damp left out of
    E_bal or with the wrong sign (the residual would be about E_damp)."""
    worst, end = balance_drift(0.01, damp=f"fix d all tribo/damp {GAMMA} {V} 0 0 integrate {mode}")
    print(f"{mode}: worst |dE_bal| {worst:.3g}, E_damp {end['E_damp']:.4g}")
    assert abs(end["E_damp"]) > 1.0
    assert worst < 0.01 * abs(end["E_damp"])


def held_block(dt, with_q=True):
    """A 4 x 4 x 4 ASPH block whose bottom layer is in no integrator, sheared; the
    held atoms' u is not integrated, so their share of the pair's energy leaves."""
    lmp = new_lammps()
    lmp.commands_string(f"""{free_block(4)}pair_style asph shear 100
pair_coeff 1 1 4.4
region rb block INF INF INF INF INF 0.5 units box
group base region rb
group mob subtract all base
fix int mob asph
compute en all tribo/energy int
timestep {dt}
""")
    n = lmp.extract_global("nlocal")
    lmp.numpy.extract_atom("smd_data_9")[:] = np.tile(0.8 * np.eye(3).ravel(), (n, 1))
    lmp.numpy.extract_atom("rho")[:] = 1.061
    lmp.numpy.extract_atom("esph")[:] = 10.0
    x = np.array(lmp.numpy.extract_atom("x"))
    v = lmp.numpy.extract_atom("v")
    v[:, 0] = 0.5 * x[:, 2]
    v[x[:, 2] < 0.5] = 0.0
    return lmp


def test_held_layer_energy_closes_the_balance():
    """KE + U + Q_out is conserved (to dt^2); KE + U alone is not. Catches: Q_out of the
    wrong atoms (the integrated ones), the wrong sign, a rectangle rule."""
    res = []
    for dt in (4e-3, 2e-3):
        lmp = held_block(dt)
        lmp.command("run 0")
        e0 = energy(lmp)
        lmp.command(f"run {int(round(0.4 / dt))}")
        e1 = energy(lmp)
        lmp.close()
        d = {k: e1[k] - e0[k] for k in NAMES}
        res.append(abs(d["E_bal"]))
        print(f"dt {dt}: dQ_out {d['Q_out']:.4g}, d(KE+U) {d['KE'] + d['U']:.4g}, "
              f"dE_bal {d['E_bal']:.3g}")
        assert abs(d["Q_out"]) > 1e-3 * abs(e0["KE"])
        assert abs(d["E_bal"]) < 0.02 * abs(d["Q_out"])
    assert res[0] / res[1] > 3.0


def test_restart_carries_the_cumulative_terms(tmp_path):
    """write_restart / read_restart: W_in (fix tribo/spring), E_damp (fix tribo/damp)
    and Q_out, Q_visc (fix asph) come back, and with them E_bal."""
    script = free_block((3, 3, 4)) + """pair_style asph shear 100
pair_coeff 1 1 4.4
region rb block INF INF INF INF INF 0.5 units box
group base region rb
group mob subtract all base
region rt block INF INF INF INF 2.5 INF units box
group top region rt
asph_shape all 0.8 0.8 0.8 0 0 0 rho 1.061 u 10
velocity mob create 0.5 3
fix int mob asph
fix s top tribo/spring 5 1.0 load 2
fix d mob tribo/damp 0.3 0.2 0 0
compute en all tribo/energy s d int
timestep 0.002
thermo_style custom step c_en[1] c_en[2] c_en[3] c_en[9] c_en[10]
thermo_modify format float %.15g
run 100
print "BEFORE $(c_en[1]:%.15g) $(c_en[2]:%.15g) $(c_en[3]:%.15g) $(c_en[9]:%.15g) $(c_en[10]:%.15g)"
write_restart r.restart
clear
read_restart r.restart
comm_modify vel yes
pair_style asph shear 100
pair_coeff 1 1 4.4
fix int mob asph
fix s top tribo/spring 5 1.0 load 2
fix d mob tribo/damp 0.3 0.2 0 0
compute en all tribo/energy s d int
thermo_style custom step c_en[1] c_en[2] c_en[3] c_en[9] c_en[10]
run 0
print "AFTER $(c_en[1]:%.15g) $(c_en[2]:%.15g) $(c_en[3]:%.15g) $(c_en[9]:%.15g) $(c_en[10]:%.15g)"
"""
    p = run_lmp(script, cwd=str(tmp_path))
    assert p.returncode == 0, p.out[-3000:]
    get = lambda tag: [float(t) for t in next(l for l in p.out.splitlines()
                                             if l.startswith(tag)).split()[1:]]
    before, after = get("BEFORE"), get("AFTER")
    print(before, after)
    assert all(abs(b) > 0 for b in before[:4])
    np.testing.assert_allclose(after, before, rtol=1e-9)


def sliding_run(tmp, np_):
    return run_smooth_example(tmp, ("reading", "paper-numbers", "slide", 0.06, "rsteps", 0,
                                    "every", 1), np=np_)


def analyze_energy(log):
    env = clean_env()
    env["PYTHONPATH"] = os.path.join(SRC, "tools")
    p = subprocess.run([PYTHON, os.path.join(SRC, "tools", "asph-analyze"), "energy", log,
                        "--skip-distance", "1.0", "--part", "f_dsl", "--part", "f_dsb", "--json"],
                       capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    return json.loads(p.stdout)


@pytest.fixture(scope="module")
def sliding(tmp_path_factory):
    t = str(tmp_path_factory.mktemp("slide"))
    return {n: sliding_run(os.path.join(t, str(n)), n) for n in (1, 2)}


def test_sliding_balance_closes_and_goes_to_the_slider_damping(sliding):
    """3 um of the small system, reading paper-numbers: over 1-3 um (once the slider has
    reached V: its KE approaches V as exp(-gamma t), 1 um = 20/gamma) the
    residual is < 1 % of the anchors' work, and 95-105 % of that work is removed by the
    slider's own damping (the spring lag pulls against the damping that holds the
    slider at V), < 1 % by the substrate's. Catches a balance that does not close, and
    a change of where the friction work goes."""
    e = analyze_energy(sliding[1])
    print(json.dumps(e, indent=1))
    w = e["delta"]["W_in"]
    assert w > 100.0
    assert abs(e["relative_residual"]) < 0.01
    assert 0.95 < e["parts"]["f_dsl"] / w < 1.05
    assert abs(e["parts"]["f_dsb"] / w) < 0.01


def test_sliding_balance_same_on_2_ranks(sliding):
    a, b = analyze_energy(sliding[1]), analyze_energy(sliding[2])
    for k in ("W_in", "E_damp", "U_con", "KE"):
        assert b["delta"][k] == pytest.approx(a["delta"][k], rel=1e-6, abs=1e-6), k


@pytest.mark.parametrize("args,pattern", [
    ("", r"compute tribo/energy: no fix IDs"),
    ("nosuch", r"compute tribo/energy: fix ID 'nosuch' does not exist"),
    ("s s", r"compute tribo/energy: fix ID 's' is given twice"),
    ("nv", r"compute tribo/energy: fix 'nv' \(fix nve\) gives none of the balance's quantities "
           r"\(work_in energy_removed heat_out energy_spring energy_contact energy_load "
           r"heat_visc\) and has no potential energy"),
])
def test_bad_arguments(args, pattern):
    expect_error(block_script(n=2, extra="""pair_style zero 1.0
pair_coeff * *
fix nv all nve
fix s all tribo/spring 1 0
""") + f"compute en all tribo/energy {args}\n", pattern)


# the names by which compute tribo/energy asks each fix (Fix::extract) and the fix that
# answers each
NAMED = {"work_in": "fix_tribo_spring", "energy_spring": "fix_tribo_spring",
         "energy_load": "fix_tribo_spring", "energy_contact": "fix_tribo_contact",
         "energy_removed": "fix_tribo_damp", "heat_out": "fix_asph", "heat_visc": "fix_asph"}


def test_each_term_is_the_named_output_of_its_fix():
    """Every input of the balance equals the output of its fix that the fix's doc page
    names for it (a held ASPH block with springs, load, damping, contact, fix addforce
    and fix spring/self, a LAMMPS fix with a potential energy, which goes to U_load).
    Catches: a term read from the wrong fix or the wrong output."""
    lmp = held_block(2e-3)
    lmp.commands_string("""region rt block INF INF INF INF 2.5 INF units box
group top region rt
region rm block INF INF INF INF 0.5 1.5 units box
group mid region rm
fix s top tribo/spring 5 1.0 load 2
fix d mob tribo/damp 0.3 0.2 0 0
fix c mid tribo/contact base 1 1 1 1.2
fix af top addforce 0 0 -0.5
fix ss mid spring/self 3.0
compute en6 all tribo/energy s d c int af ss
run 30
""")
    e = energy(lmp, "en6")
    G, V = LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR
    vec = lambda fid, k: lmp.extract_fix(fid, G, V, k)
    sca = lambda fid: lmp.extract_fix(fid, G, 0)
    expect = {"W_in": vec("s", 5), "U_spr": sca("s"), "U_load": vec("s", 6) + sca("af") + sca("ss"),
              "U_con": sca("c"), "E_damp": sca("d"), "Q_out": vec("int", 4),
              "Q_visc": vec("int", 5)}
    lmp.close()
    print({k: (e[k], v) for k, v in expect.items()})
    for k, v in expect.items():
        assert v != 0.0, k
        assert e[k] == pytest.approx(v, rel=1e-14, abs=0.0), k


def test_the_balance_reads_the_fixes_by_name_not_by_position():
    """compute tribo/energy takes its inputs through Fix::extract() by name, so the
    order of a fix's global vector does not enter: its source reads no fix's vector
    or scalar by position (compute_vector) and compares no style names (strcmp); each
    name it asks for is answered in the extract() of the fix that owns it and listed
    on that fix's doc page and on the compute's. (The values themselves are checked in
    test_each_term_is_the_named_output_of_its_fix.) This reads the source: the
    package has no fix whose vector could be reordered at run time."""
    src = os.path.join(SRC, "src", "ASPH-TRIBO")
    code = open(os.path.join(src, "compute_tribo_energy.cpp")).read()
    assert "compute_vector(" not in code.replace("void ComputeTriboEnergy::compute_vector(", "")
    assert "strcmp" not in code
    # fix->style once: in the error message that names the fix
    assert code.count("->style") == 1 and 'potential energy", id, fix->style);' in code
    assert "->extract(" in code
    energy_doc = open(os.path.join(SRC, "doc", "compute_tribo_energy.md")).read()
    for name, fix in NAMED.items():
        assert f'{{"{name}", ' in code, name
        fix_src = open(os.path.join(src, fix + ".cpp")).read()
        body = fix_src[fix_src.index("::extract(const char *name, int &dim)"):]
        assert f'"{name}"' in body[:body.index("\n}\n")], (name, fix)
        assert f"`{name}`" in open(os.path.join(SRC, "doc", fix + ".md")).read(), (name, fix)
        assert f"`{name}`" in energy_doc, name
