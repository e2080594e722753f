"""fix tribo/damp (paper eq. 17): the velocity decays towards V as exp(-gamma t)
(integrate exact, to round-off, also at gamma dt = 10) or as the explicit scheme's
(1 - gamma dt) per step (integrate force), and the cumulative energy removed is the
kinetic energy taken away (thermo econserve stays constant)."""

import numpy as np
import pytest
from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR

from asph_testutil import block_script, new_lammps, run_lmp

VREF = np.array([1.0, -2.0, 0.5])
MASS = 1.061


def by_id(lmp, name):
    ids = np.array(lmp.numpy.extract_atom("id"))
    return np.array(lmp.numpy.extract_atom(name), copy=True)[np.argsort(ids)]


def free_atoms(gamma, dt, mode, seed=5, vref=VREF):
    """8 free atoms (pair zero, fix nve) with random velocities, damped towards vref."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=2, extra=f"""pair_style zero 1.0
pair_coeff * *
fix int all nve
fix d all tribo/damp {gamma} {vref[0]} {vref[1]} {vref[2]} integrate {mode}
timestep {dt}
thermo_style custom step ke ecouple econserve
"""))
    rng = np.random.default_rng(seed)
    v = lmp.numpy.extract_atom("v")
    v[:] = rng.normal(scale=3.0, size=v.shape)
    return lmp, by_id(lmp, "v")


def kinetic(v):
    return 0.5 * MASS * (v ** 2).sum()


def test_exact_decay_is_exp_minus_gamma_t():
    """Paper's gamma = 1e3 /us at dt = 1e-4 us, 50 steps: v - V = (v0 - V) exp(-5).
    Catches: exp(-gamma dt / 2) or applying it twice a step, damping towards 0
    instead of V, damping applied before the integrator's second half kick with
    an extra force (none here), mass in the exponent."""
    lmp, v0 = free_atoms(1e3, 1e-4, "exact")
    lmp.command("run 50")
    v = by_id(lmp, "v")
    np.testing.assert_allclose(v - VREF, (v0 - VREF) * np.exp(-5.0), rtol=1e-11, atol=1e-14)
    removed = lmp.extract_fix("d", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR)
    assert removed == pytest.approx(kinetic(v0) - kinetic(v), rel=1e-11)
    lmp.close()


def test_exact_uses_the_step_dt_under_adaptive_time_step():
    """fix dt/reset, defined before fix tribo/damp, changes dt in end_of_step before the
    damping runs; the damping must still use the dt of the step just taken, so that
    v - V = (v0 - V) exp(-gamma * elapsed time) with the elapsed time of the steps.
    Catches: exp(-gamma * update->dt) read after the change (off by a factor that
    depends on how much dt changed)."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=2, extra=f"""pair_style zero 1.0
pair_coeff * *
fix int all nve
fix adapt all dt/reset 1 1e-6 1e-3 0.002 units box
fix d all tribo/damp 500 {VREF[0]} {VREF[1]} {VREF[2]}
timestep 1e-3
"""))
    rng = np.random.default_rng(6)
    v = lmp.numpy.extract_atom("v")
    v[:] = rng.normal(scale=3.0, size=v.shape)
    v0 = by_id(lmp, "v")
    lmp.command("run 40")
    lmp.command("run 0")    # brings atime up to date
    elapsed = lmp.extract_global("atime")
    assert 40 * 1e-6 < elapsed < 40 * 1e-3 * 0.9    # dt did change
    v = by_id(lmp, "v")
    np.testing.assert_allclose(v - VREF, (v0 - VREF) * np.exp(-500 * elapsed), rtol=1e-9)
    lmp.close()


def test_exact_stable_at_gamma_dt_10():
    """gamma dt = 10: still exactly exp(-10) per step, no overshoot (v keeps its
    sign), no blow-up (V = 0, so that v itself resolves e^-40).
    Catches: an explicit update (factor 1 - 10 = -9 per step)."""
    lmp, v0 = free_atoms(1e3, 1e-2, "exact", vref=(0.0, 0.0, 0.0))
    for step in range(1, 5):
        lmp.command("run 1")
        v = by_id(lmp, "v")
        np.testing.assert_allclose(v, v0 * np.exp(-10.0 * step), rtol=1e-12)
        assert (np.sign(v) == np.sign(v0)).all()
    lmp.close()


@pytest.mark.parametrize("gdt", [0.1, 1.0, 10.0])
def test_exact_on_springs_stable_and_its_accuracy_limit(gdt):
    """Damped springs (K = 104, m = 1.061, gamma = 1e3: overdamped) with fix nve +
    tribo/damp exact. The splitting (Verlet, then the exact damping) is stable for
    any gamma dt: the displacement decays monotonically. Its relaxation rate is the
    exact slow rate lambda = (gamma - sqrt(gamma^2 - 4K/m))/2 times
    z/(e^z - 1) + z/2 = 1 + z^2/12 + ..., z = gamma dt (the Verlet kicks move the atom
    by F dt^2/2m a step on top of the damped velocity): 1.0008 at the paper's
    z = 0.1, 1.08 at z = 1, 5.0 at z = 10. Measured to 0.3%.
    Catches: an unstable or oscillating update; a damping that is not exp(-gamma dt)."""
    gamma, K = 1e3, 104.0
    dt = gdt / gamma
    nrun = int(round(0.1 / dt))    # 0.1 us chunks, 1 us in all
    lmp = new_lammps()
    lmp.commands_string(block_script(n=2, extra=f"""pair_style zero 1.0
pair_coeff * *
fix int all nve
fix s all tribo/spring {K} 0
fix d all tribo/damp {gamma} 0 0 0
timestep {dt}
displace_atoms all move 0.1 0.05 0.02 units box
"""))
    x0 = by_id(lmp, "x0")
    dev = []
    for _ in range(11):
        lmp.command(f"run {nrun}")
        dev.append((by_id(lmp, "x") - x0)[:, 0])
    dev = np.array(dev)
    assert np.isfinite(dev).all() and (dev > 0).all()
    assert (np.diff(dev, axis=0) < 0).all()
    rate = -np.log(dev[-1] / dev[0]) / (10 * nrun * dt)
    lam = (gamma - np.sqrt(gamma ** 2 - 4 * K / MASS)) / 2
    np.testing.assert_allclose(rate / lam, gdt / np.expm1(gdt) + gdt / 2, rtol=3e-3)
    lmp.close()


def test_force_mode_discrete_decay_and_rate():
    """integrate force, gamma dt = 0.01: velocity Verlet with the force from the
    half-step velocity gives (v_n - V) = (v0 - V) (1 - g/2)^2 (1 - g)^(n-1), g = gamma dt
    (exactly, to round-off), i.e. a decay rate within 0.6% of gamma.
    Catches: wrong sign or mass factor of the force, V ignored, force applied twice."""
    gamma, dt, n = 1e3, 1e-5, 200
    g = gamma * dt
    lmp, v0 = free_atoms(gamma, dt, "force")
    lmp.command(f"run {n}")
    v = by_id(lmp, "v")
    np.testing.assert_allclose(v - VREF, (v0 - VREF) * (1 - g / 2) ** 2 * (1 - g) ** (n - 1),
                               rtol=1e-10)
    rate = -np.log((v - VREF) / (v0 - VREF)) / (n * dt)
    np.testing.assert_allclose(rate, gamma, rtol=6e-3)
    # energy removed: rectangle rule on the half-step velocities, within 1%
    removed = lmp.extract_fix("d", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR)
    assert removed == pytest.approx(kinetic(v0) - kinetic(v), rel=1e-2)
    lmp.close()


def test_econserve_constant_with_exact_damping():
    """thermo econserve = etotal + ecouple: the damping's removed energy is reported
    as ecouple, so with no other forces econserve stays at its initial value."""
    lmp, v0 = free_atoms(300.0, 1e-3, "exact")
    lmp.command("run 30")
    econserve = lmp.get_thermo("econserve")
    assert econserve == pytest.approx(kinetic(v0), rel=1e-12)
    assert lmp.get_thermo("ecouple") > 0.0
    lmp.close()


def test_force_mode_warns_above_gamma_dt_1():
    """1 < gamma dt < 2 in force mode: a warning that names gamma*dt (oscillating but
    bounded); gamma dt >= 2 is an error (see test_errors.py)."""
    p = run_lmp(block_script(n=2, extra="""pair_style zero 1.0
pair_coeff * *
fix int all nve
fix d all tribo/damp 1e3 0 0 0 integrate force
timestep 1.5e-3
run 3
"""))
    assert p.returncode == 0, p.out[-2000:]
    assert "WARNING: fix tribo/damp integrate force: gamma*dt = 1.5 > 1" in p.out


@pytest.mark.parametrize("mode", ["exact", "force"])
def test_components_damp_only_the_named_ones(mode):
    """components xy: v_x, v_y decay towards V_x, V_y as with all three, v_z is left
    exactly as it was, and the energy removed is the x, y kinetic energy taken away.
    Catches: the keyword ignored (v_z damped), the mask applied to the wrong index,
    the removed energy counted over all three components."""
    gamma, dt, n = 1e3, 1e-4, 50
    lmp, v0 = free_atoms(gamma, dt, mode)
    lmp.command(f"fix d all tribo/damp {gamma} {VREF[0]} {VREF[1]} {VREF[2]} "
                f"integrate {mode} components xy")
    lmp.command(f"run {n}")
    v = by_id(lmp, "v")
    np.testing.assert_array_equal(v[:, 2], v0[:, 2])
    g = gamma * dt
    decay = np.exp(-g * n) if mode == "exact" else (1 - g / 2) ** 2 * (1 - g) ** (n - 1)
    np.testing.assert_allclose(v[:, :2] - VREF[:2], (v0[:, :2] - VREF[:2]) * decay,
                               rtol=1e-10, atol=1e-13)
    if mode == "exact":
        removed = lmp.extract_fix("d", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR)
        assert removed == pytest.approx(kinetic(v0[:, :2]) - kinetic(v[:, :2]), rel=1e-11)
    lmp.close()

