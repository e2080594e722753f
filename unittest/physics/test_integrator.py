"""fix asph: the integrator is of second order in every field, and the CFL time
step (doc/fix_asph.md) is what the documentation says, reported, and applied
with keyword cfl (update->dt and the simulated time bookkeeping)."""

import re

import numpy as np
import pytest

from asph_testutil import free_block, new_lammps, run_lmp

MASS = 1.061
FIX = "int"


def block(dt, fixargs="", n=6, g=0.8, shear=100.0, u0=10.0, seed=1, log=None, prec="double"):
    lmp = new_lammps() if log is None else new_lammps("-log", log)
    lmp.commands_string(f"""{free_block(n, MASS)}pair_style asph shear {shear} precision {prec}
pair_coeff 1 1 {3.5 / g}
fix {FIX} all asph {fixargs}
timestep {dt}
""")
    rng = np.random.default_rng(seed)
    nl = lmp.extract_global("nlocal")
    G = np.array([g * np.eye(3) + 0.05 * np.diag(rng.uniform(-1, 1, 3)) for _ in range(nl)])
    lmp.numpy.extract_atom("smd_data_9")[:] = G.reshape(nl, 9)
    lmp.numpy.extract_atom("rho")[:] = MASS
    lmp.numpy.extract_atom("esph")[:] = u0 * (1 + 0.1 * rng.uniform(-1, 1, nl))
    lmp.numpy.extract_atom("v")[:] = rng.normal(0.0, 0.5, (nl, 3))
    return lmp


def final_state(dt, T=0.4, prec="double"):
    lmp = block(dt, prec=prec)
    lmp.command(f"run {int(round(T / dt))}")
    out = {f: np.array(lmp.gather_atoms(f, 1, c)) for f, c in
           [("x", 3), ("v", 3), ("rho", 1), ("esph", 1), ("smd_stress", 6), ("smd_data_9", 9)]}
    lmp.close()
    return out


# Catches: a scheme of first order in rho, u, S or G, such as half-kicking them
# and taking the rates at the half-kicked values (LAMMPS' fix sph does this for
# rho and e): the differences between dt, dt/2 and dt/4 then shrink by 2, not 4.
# (in both precisions: the bounds hold for mixed too, doc/pair_asph.md)
@pytest.mark.parametrize("prec", ["double", "mixed"])
def test_second_order_in_every_field(prec):
    s = [final_state(dt, prec=prec) for dt in (0.02, 0.01, 0.005)]
    for f in s[0]:
        d1 = np.abs(s[0][f] - s[1][f]).max()
        d2 = np.abs(s[1][f] - s[2][f]).max()
        print(f"{f}: |q(dt) - q(dt/2)| = {d1:.3g}, |q(dt/2) - q(dt/4)| = {d2:.3g}, "
              f"ratio {d1 / d2:.2f}")
        assert 3.3 < d1 / d2 < 4.7, f


def cfl_reference(lmp, C, shear=100.0, h_cr=1.4):
    """C min_i h_min/c_sig, h_min = 1/lambda_max(G), c_sig^2 = c^2 + 4/3 mu_s/rho"""
    G = np.array(lmp.numpy.extract_atom("smd_data_9")).reshape(-1, 3, 3)
    rho = np.array(lmp.numpy.extract_atom("rho"))
    u = np.array(lmp.numpy.extract_atom("esph"))
    h = 1.0 / np.linalg.eigvalsh(G)[:, 2]
    c2 = h_cr * (h_cr - 1) * np.maximum(u, 0)
    return C * np.min(h / np.sqrt(c2 + 4.0 / 3.0 * shear / rho))


# Catches: a CFL estimate that is not the documented one (shortest axis, signal
# speed with the shear modulus, default C = 0.3), and one not reported.
def test_cfl_estimate_reported(tmp_path):
    log = str(tmp_path / "log")
    lmp = block(0.01, log=log)
    lmp.command("run 3")
    dt_cfl = lmp.extract_fix(FIX, 0, 0)
    ref = cfl_reference(lmp, 0.3)
    assert np.isclose(dt_cfl, ref, rtol=1e-12), (dt_cfl, ref)
    assert lmp.extract_global("dt") == 0.01          # only reported without cfl
    lmp.close()
    text = open(log).read()
    m = re.search(r"fix asph: CFL time step (\S+) = C h_min/c_sig with C = 0.3, limited by "
                  r"atom \d+ .*time step not changed", text)
    assert m, text[-2000:]


# Catches: an adaptive step that is not applied every step, a dtmax that does not
# cap it, and simulated time that is not the sum of the steps taken (the update->
# atime/atimestep bookkeeping of fix dt/reset).
def test_adaptive_time_step(tmp_path):
    lmp = block(1e-4, fixargs="cfl 0.25")
    lmp.command("thermo_style custom step dt time f_int")
    lmp.command("thermo_modify format float %.17g")
    lmp.command("thermo 1")
    lmp.command(f"log {tmp_path / 'log'}")
    lmp.command("run 20")
    assert np.isclose(lmp.extract_global("dt"), cfl_reference(lmp, 0.25), rtol=1e-12)
    lmp.close()
    rows = []
    for line in open(tmp_path / "log"):
        w = line.split()
        if len(w) == 4 and w[0].isdigit():
            rows.append([float(s) for s in w])
    rows = np.array(rows)
    step, dt, time, dtc = rows.T
    assert len(step) == 21 and rows[0, 1] != 1e-4       # reset at setup already
    assert np.allclose(dt, dtc, rtol=0, atol=0)          # dt = estimate after each step
    assert np.allclose(np.diff(time), dt[:-1], rtol=1e-13)   # step k used dt of step k-1
    assert np.ptp(dt) > 0                                # the estimate moves

    lmp = block(1e-4, fixargs="cfl 0.25 dtmax 0.005")
    lmp.command("run 5")
    assert lmp.extract_global("dt") == 0.005
    lmp.close()


def test_large_step_warns():
    script = """units micro
atom_style asph
boundary s s s
comm_modify vel yes
lattice sc 1.0
region box block 0 3 0 3 0 3
create_box 1 box
create_atoms 1 box
mass 1 1.061
asph_shape all 0.8 0.8 0.8 0 0 0 rho 1.061 u 1.0
pair_style asph shear 100
pair_coeff 1 1 4.5
fix int all asph
timestep 0.1
run 0
"""
    p = run_lmp(script)
    assert p.returncode == 0, p.out[-2000:]
    assert re.search(r"WARNING: fix asph: timestep 0.1 is larger than the CFL estimate", p.out)


def state(lmp):
    return np.concatenate([np.array(lmp.gather_atoms(f, 1, c)) for f, c in
                           [("x", 3), ("v", 3), ("rho", 1), ("esph", 1), ("smd_stress", 6),
                            ("smd_data_9", 9)]])


# Catches: fix state that does not survive between runs (`run N pre no` must continue
# bit for bit), and a run start that changes more than the documented re-evaluation
# of the rates at the corrected state (vest = v), an O(dt^3) effect.
@pytest.mark.parametrize("prec", ["double", "mixed"])
def test_run_continuation(prec):
    out = {}
    for name, runs in [("one", ["run 20"]), ("pre_no", ["run 10", "run 10 pre no post no"]),
                       ("split", ["run 10", "run 10"])]:
        lmp = block(0.01, prec=prec)
        for r in runs:
            lmp.command(r)
        out[name] = state(lmp)
        lmp.close()
    scale = np.abs(out["one"]).max()
    assert np.array_equal(out["one"], out["pre_no"])
    split = np.abs(out["one"] - out["split"]).max() / scale
    print(f"run 20 vs run 10 + run 10: {split:.3g} (relative)")
    assert 0 < split < 1e-4


# Catches: `G fixed` that still moves G (by round-off too: an added zero rate, the
# symmetrisation) or that stops the other fields; `G evolve` that is not the default
# or does not move G.
@pytest.mark.parametrize("prec", ["double", "mixed"])
def test_G_fixed_and_G_evolve(prec):
    fields = [("x", 3), ("v", 3), ("rho", 1), ("esph", 1), ("smd_stress", 6), ("smd_data_9", 9)]
    start, end = {}, {}
    for mode in ("", "G evolve", "G fixed"):
        lmp = block(0.01, fixargs=mode, prec=prec)
        start[mode] = {f: np.array(lmp.gather_atoms(f, 1, c)) for f, c in fields}
        lmp.command("run 40")
        end[mode] = {f: np.array(lmp.gather_atoms(f, 1, c)) for f, c in fields}
        lmp.close()
    for f, _ in fields:
        assert np.array_equal(end[""][f], end["G evolve"][f]), f
    fixed, evolve = end["G fixed"], end["G evolve"]
    assert np.array_equal(fixed["smd_data_9"], start["G fixed"]["smd_data_9"])
    assert np.abs(evolve["smd_data_9"] - start["G evolve"]["smd_data_9"]).max() > 1e-3
    for f in ("x", "v", "rho", "esph", "smd_stress"):
        change = np.abs(fixed[f] - start["G fixed"][f]).max()
        print(f"G fixed: max change of {f} over the run {change:.3g}")
        assert change > 1e-3, f
