"""fix tribo/spring (paper eq. 18): per-atom force against the formula for prescribed
positions, image flags and reference positions; the moving anchor x0 + V t with t
summed over time steps of different sizes; the load keyword; spring energy and
virial through fix_modify; output vector and per-atom array."""

import numpy as np
import pytest
from lammps import LMP_STYLE_ATOM, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, LMP_TYPE_SCALAR, \
    LMP_TYPE_VECTOR

from asph_testutil import block_script, new_lammps

K = 7.5
L = 3.0    # box length of the 3x3x3 block (lattice spacing 1)


def by_id(lmp, arr):
    """Rows of a per-atom array in atom-ID order."""
    ids = np.array(lmp.numpy.extract_atom("id"))
    return np.array(arr, copy=True)[np.argsort(ids)]


def pack_image(img):
    """LAMMPS' packed image flags (32-bit imageint, 10 bits per dimension)."""
    img = np.asarray(img) + 512
    return (img[:, 2] << 20) | (img[:, 1] << 10) | img[:, 0]


def make_system(fixargs, seed=1, pbc="p p p"):
    """27 atoms at random positions with random image flags and random x0; no
    integrator, pair zero (so f is the fix's force alone). Returns lmp and the
    prescribed unwrapped positions and x0, in atom-ID order."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=3, extra=f"change_box all boundary {pbc}\n"
                                     "atom_modify sort 0 0.0\n"
                                     "pair_style zero 1.0\npair_coeff * *\n"))
    rng = np.random.default_rng(seed)
    n = lmp.extract_global("nlocal")
    x = lmp.numpy.extract_atom("x")
    x0 = lmp.numpy.extract_atom("x0")
    image = lmp.numpy.extract_atom("image")
    img = rng.integers(-2, 3, size=(n, 3))
    x[:] = rng.uniform(0.0, L, size=(n, 3))
    image[:] = pack_image(img)
    x0[:] = rng.uniform(-1.0, 4.0, size=(n, 3))
    xu = by_id(lmp, x + img * L)
    ref = by_id(lmp, x0)
    lmp.command("fix s all tribo/spring " + fixargs)
    return lmp, xu, ref


def forces(lmp, fid="s"):
    return (by_id(lmp, lmp.numpy.extract_atom("f")),
            by_id(lmp, lmp.numpy.extract_fix(fid, LMP_STYLE_ATOM, LMP_TYPE_ARRAY)))


@pytest.mark.parametrize("comp", ["xyz", "xz", "y"])
def test_force_formula_unwrapped(comp):
    """F = K (x0 - x_unwrapped) on the active components, 0 on the others.
    Catches: wrapped instead of unwrapped x (image flags are up to +-2 boxes),
    reversed sign, components keyword ignored or mis-mapped, K mis-scaled,
    per-atom array differing from the force actually applied."""
    lmp, xu, x0 = make_system(f"{K} 0.0 components {comp}")
    lmp.command("run 0")
    f, arr = forces(lmp)
    on = np.array([c in comp for c in "xyz"], dtype=float)
    expect = K * (x0 - xu) * on
    np.testing.assert_allclose(f, expect, rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(arr, expect, rtol=1e-13, atol=1e-12)
    total = [lmp.extract_fix("s", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, k) for k in range(3)]
    np.testing.assert_allclose(total, expect.sum(axis=0), rtol=1e-12, atol=1e-10)
    lmp.close()


def test_anchor_moves_with_V_t_over_changing_dt():
    """Held atoms (no integrator) at x = x0: F_x = K V t with t = sum of the time
    steps taken, here 40 steps of 1e-3 then 25 of 4e-3 (t = 0.14). Catches: t not
    advanced, t = step * current dt (0.26 here), V applied to y or z, wrong sign."""
    V = 50.0
    lmp = new_lammps()
    lmp.commands_string(block_script(n=2, extra="pair_style zero 1.0\npair_coeff * *\n"
                                     f"fix s all tribo/spring {K} {V}\ntimestep 1e-3\n"))
    lmp.command("run 40")
    lmp.command("timestep 4e-3")
    lmp.command("run 25")
    t = 40 * 1e-3 + 25 * 4e-3
    f, arr = forces(lmp)
    np.testing.assert_allclose(f[:, 0], K * V * t, rtol=1e-12)
    np.testing.assert_allclose(f[:, 1:], 0.0, atol=1e-12)
    np.testing.assert_allclose(arr, f, rtol=1e-14)
    assert lmp.extract_fix("s", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 3) == pytest.approx(t, 1e-13)
    assert lmp.extract_fix("s", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 4) == pytest.approx(V * t, 1e-13)
    lmp.close()


def test_sliding_time_follows_an_adaptive_time_step():
    """fix dt/reset changes dt every step: t (vector element 4) equals LAMMPS' elapsed
    time atime. Catches: t built from a fixed or a stale dt."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=2, extra="""pair_style zero 1.0
pair_coeff * *
fix int all nve
fix adapt all dt/reset 1 1e-6 1e-3 0.002 units box
fix s all tribo/spring 104 50
timestep 1e-3
velocity all set 2.0 1.0 0.5
run 30
run 0
"""))
    atime = lmp.extract_global("atime")
    assert 30 * 1e-6 < atime < 30 * 1e-3 * 0.9    # dt did change
    assert lmp.extract_fix("s", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 3) == \
        pytest.approx(atime, rel=1e-12)
    lmp.close()


def test_load_spread_evenly_and_kept_out_of_spring_outputs():
    """load Fz: each of the N atoms gets -Fz/N along z on top of its spring force; the
    per-atom array and the vector hold the spring force alone (what eq. 20-21 sum).
    Catches: load on one atom or not divided by N, wrong sign (+z), load counted as
    spring force (F_nor would then include the load twice)."""
    Fz = 54.0
    lmp, xu, x0 = make_system(f"{K} 0.0 load {Fz}", seed=2)
    lmp.command("run 0")
    f, arr = forces(lmp)
    spring = K * (x0 - xu)
    np.testing.assert_allclose(arr, spring, rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(f - spring, np.tile([0.0, 0.0, -Fz / 27], (27, 1)), atol=1e-11)
    assert (f - spring)[:, 2].sum() == pytest.approx(-Fz, rel=1e-13)
    vz = lmp.extract_fix("s", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 2)
    assert vz == pytest.approx(spring[:, 2].sum(), rel=1e-12)
    lmp.close()


def test_energy_and_virial_with_fix_modify():
    """fix_modify energy yes: pe = sum 1/2 K |d|^2 (active components only);
    fix_modify virial yes: pressure virial = sum x_u (x) F over spring and load forces.
    Catches: energy missing the 1/2 or counting inactive components, energy not
    reaching thermo pe, virial with wrapped x or without the load, xy/yx swapped."""
    Fz = 10.0
    lmp, xu, x0 = make_system(f"{K} 0.0 components xz load {Fz}", seed=3)
    lmp.commands_string("""fix_modify s energy yes virial yes
compute p all pressure NULL virial
thermo_style custom step pe c_p[1] c_p[2] c_p[3] c_p[4] c_p[5] c_p[6]
run 0""")
    d = (x0 - xu) * np.array([1.0, 0.0, 1.0])
    energy = 0.5 * K * (d ** 2).sum()
    assert lmp.extract_fix("s", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR) == pytest.approx(energy, 1e-12)
    assert lmp.extract_compute("thermo_pe", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR) == \
        pytest.approx(energy, 1e-12)

    fa = K * d + np.array([0.0, 0.0, -Fz / 27])
    w = np.einsum("ia,ib->ab", xu, fa)
    expect = np.array([w[0, 0], w[1, 1], w[2, 2], w[0, 1], w[0, 2], w[1, 2]])
    vol = L ** 3
    p = np.array(lmp.numpy.extract_compute("p", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR))
    np.testing.assert_allclose(p * vol / lmp.extract_global("nktv2p"), expect, rtol=1e-11,
                               atol=1e-9)
    lmp.close()


def test_energy_off_by_default():
    """Without fix_modify the spring energy is not in pe (LAMMPS' convention)."""
    lmp, _, _ = make_system(f"{K} 0.0", seed=4)
    lmp.command("run 0")
    assert lmp.extract_fix("s", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR) > 0.0
    assert lmp.extract_compute("thermo_pe", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR) == 0.0
    lmp.close()
