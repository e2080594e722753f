"""fix tribo/contact (paper eq. 19): forces on random configurations against a
brute-force numpy reference with minimum-image distances (per-atom array, f, energy,
total, pair count, virial), Newton's third law, the r_cut edge, newton_pair on/off.
Parallel runs are in test_mpi.py."""

import numpy as np
import pytest
from lammps import LMP_STYLE_ATOM, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, LMP_TYPE_SCALAR, \
    LMP_TYPE_VECTOR

from asph_testutil import new_lammps

KC = np.array([1.5, 2.5, 4.0])    # unequal, so that a component mix-up shows
RCUT = 1.0
BOX = np.array([4.0, 4.0, 3.0])


def by_id(lmp, arr):
    ids = np.array(lmp.numpy.extract_atom("id"))
    return np.array(arr, copy=True)[np.argsort(ids)]


def system(n1=30, n2=30, n3=10, seed=7, newton="on", fixargs=None):
    """Box 4 x 4 x 3, periodic in x and y. Type 2 = `slider` (the fix's group),
    type 1 = `sub` (group2), type 3 = neither; random positions, the two layers
    overlapping in z so that there are many pairs, also across the periodic sides."""
    lmp = new_lammps()
    lmp.commands_string(f"""units micro
atom_style asph
atom_modify map array sort 0 0.0
newton {newton}
boundary p p f
region box block 0 {BOX[0]} 0 {BOX[1]} 0 {BOX[2]}
create_box 3 box
create_atoms 1 random {n2} {seed} box
create_atoms 2 random {n1} {seed + 1} box
create_atoms 3 random {n3} {seed + 2} box
mass * 1.061
group sub type 1
group slider type 2
pair_style zero 1.5
pair_coeff * *
""")
    rng = np.random.default_rng(seed)
    x = lmp.numpy.extract_atom("x")
    types = np.array(lmp.numpy.extract_atom("type"))
    x[:, :2] = rng.uniform(0.0, 4.0, size=(len(types), 2))
    x[:, 2] = np.where(types == 1, rng.uniform(0.5, 1.5, len(types)),
                       rng.uniform(1.2, 2.2, len(types)))
    args = fixargs or f"{KC[0]} {KC[1]} {KC[2]} {RCUT}"
    lmp.command(f"fix c slider tribo/contact sub {args}")
    return lmp


def reference(x, types, kc=KC, rcut=RCUT):
    """Eq. 19 by brute force over all (slider, sub) pairs, minimum image in x, y.
    Returns per-atom forces, energy, virial (xx yy zz xy xz yz), pair count."""
    f = np.zeros_like(x)
    energy, virial, npairs = 0.0, np.zeros(6), 0
    for i in np.where(types == 2)[0]:
        for j in np.where(types == 1)[0]:
            d = x[i] - x[j]
            d[:2] -= BOX[:2] * np.round(d[:2] / BOX[:2])
            r = np.linalg.norm(d)
            if r >= rcut:
                continue
            fi = -kc * (r - rcut) * d / r
            f[i] += fi
            f[j] -= fi
            energy += 0.5 * (kc * ((rcut - r) * d / r) ** 2).sum()
            virial += [d[0] * fi[0], d[1] * fi[1], d[2] * fi[2],
                       d[0] * fi[1], d[0] * fi[2], d[1] * fi[2]]
            npairs += 1
    return f, energy, virial, npairs


def state(lmp):
    x = by_id(lmp, lmp.numpy.extract_atom("x"))
    types = by_id(lmp, lmp.numpy.extract_atom("type"))
    f = by_id(lmp, lmp.numpy.extract_atom("f"))
    fc = by_id(lmp, lmp.numpy.extract_fix("c", LMP_STYLE_ATOM, LMP_TYPE_ARRAY))
    return x, types, f, fc


@pytest.mark.parametrize("newton", ["on", "off"])
def test_forces_match_brute_force(newton):
    """Per-atom force (array and f), energy, total force on the group, pair count.
    Catches: forces between atoms of the same group or on atoms of neither group,
    no minimum image (pairs across the periodic sides), an attractive branch beyond
    rcut, reversed sign, Kx/Ky/Kz mixed up, pairs counted twice or once only (the
    full-list scheme), dependence on newton_pair."""
    lmp = system(newton=newton)
    lmp.command("run 0")
    x, types, f, fc = state(lmp)
    fref, eref, _, nref = reference(x, types)
    assert nref > 20    # the configuration has enough contacts to mean something
    np.testing.assert_allclose(fc, fref, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(f, fref, rtol=1e-12, atol=1e-12)
    assert not fc[types == 3].any()
    assert lmp.extract_fix("c", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR) == pytest.approx(eref, 1e-12)
    total = [lmp.extract_fix("c", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, k) for k in range(4)]
    np.testing.assert_allclose(total[:3], fref[types == 2].sum(axis=0), rtol=1e-11, atol=1e-11)
    assert total[3] == nref
    lmp.close()


def test_newton_third_law():
    """One slider and one substrate atom at random relative positions: F_j = -F_i
    exactly; in the random system, the totals on the two groups cancel.
    Catches: a force applied to one side only, or with a different expression."""
    rng = np.random.default_rng(11)
    lmp = system(n1=1, n2=1, n3=0)
    x = lmp.numpy.extract_atom("x")
    types = np.array(lmp.numpy.extract_atom("type"))
    for _ in range(5):
        d = rng.normal(size=3)
        d *= rng.uniform(0.2, 0.95) * RCUT / np.linalg.norm(d)
        x[types == 1] = [2.0, 2.0, 1.5]
        x[types == 2] = [2.0, 2.0, 1.5] + d
        lmp.command("run 0")
        _, t, _, fc = state(lmp)
        np.testing.assert_array_equal(fc[t == 2][0], -fc[t == 1][0])
        assert np.abs(fc).max() > 0.01
    lmp.close()

    lmp = system(seed=12)
    lmp.command("run 0")
    _, t, _, fc = state(lmp)
    s1, s2 = fc[t == 2].sum(axis=0), fc[t == 1].sum(axis=0)
    np.testing.assert_allclose(s1 + s2, 0.0, atol=1e-12 * np.abs(fc).sum())
    lmp.close()


@pytest.mark.parametrize("factor, inside", [(1 - 1e-9, True), (1.0, False), (1 + 1e-9, False),
                                            (0.5, True)])
def test_rcut_edge(factor, inside):
    """A pair along (1, 2, 2)/3 at r = rcut (1 - 1e-9): force K_a rcut 1e-9 d_a / r,
    pair counted; at r = rcut (along z, so that r is exact) and r = rcut (1 + 1e-9):
    exactly zero, not counted.
    Catches: a cut at r <= rcut that counts a zero-force pair, an offset or a
    force that jumps at rcut, the cutoff applied to r^2 or to another length."""
    lmp = system(n1=1, n2=1, n3=0)
    x = lmp.numpy.extract_atom("x")
    types = np.array(lmp.numpy.extract_atom("type"))
    e = np.array([1.0, 2.0, 2.0]) / 3.0 if factor != 1.0 else np.array([0.0, 0.0, 1.0])
    r = factor * RCUT
    x[types == 1] = [2.0, 2.0, 1.0]
    x[types == 2] = [2.0, 2.0, 1.0] + r * e
    lmp.command("run 0")
    xs, t, _, fc = state(lmp)
    d = xs[t == 2][0] - xs[t == 1][0]
    rr = np.linalg.norm(d)
    npairs = lmp.extract_fix("c", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 3)
    if inside:
        np.testing.assert_allclose(fc[t == 2][0], KC * (RCUT - rr) * d / rr, rtol=1e-6)
        assert (fc[t == 2][0] > 0).all() and npairs == 1
    else:
        assert not fc.any() and npairs == 0
    lmp.close()


def test_energy_and_virial_with_fix_modify():
    """fix_modify energy yes: pe = sum_pairs sum_a 1/2 K_a ((rcut - r) d_a / r)^2;
    fix_modify virial yes: the pressure's virial = sum_pairs d (x) F_i.
    Catches: energy counted twice (each pair is seen from both sides) or not half
    per side, virial of one side only, xy/yx swapped (unequal K makes them differ)."""
    lmp = system(seed=13)
    lmp.commands_string("""fix_modify c energy yes virial yes
compute p all pressure NULL virial
thermo_style custom step pe c_p[1] c_p[2] c_p[3] c_p[4] c_p[5] c_p[6]
run 0""")
    x, types, _, _ = state(lmp)
    _, eref, wref, _ = reference(x, types)
    assert lmp.extract_compute("thermo_pe", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR) == \
        pytest.approx(eref, 1e-12)
    p = np.array(lmp.numpy.extract_compute("p", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR))
    vol = BOX.prod()
    np.testing.assert_allclose(p * vol / lmp.extract_global("nktv2p"), wref, rtol=1e-10,
                               atol=1e-10)
    lmp.close()


def test_equal_K_is_conservative():
    """With Kx = Ky = Kz the force is -grad of the reported energy 1/2 K (r - rcut)^2:
    central finite difference of the energy against F for a moved slider atom."""
    lmp = system(seed=14, fixargs=f"3.0 3.0 3.0 {RCUT}")
    lmp.command("run 0")
    ids = np.array(lmp.numpy.extract_atom("id"))
    types = np.array(lmp.numpy.extract_atom("type"))
    fc = np.array(lmp.numpy.extract_fix("c", LMP_STYLE_ATOM, LMP_TYPE_ARRAY))
    k = int(np.argmax(np.where(types == 2, np.abs(fc).sum(axis=1), 0)))
    tag = ids[k]
    h = 1e-6
    grad = np.zeros(3)
    for a in range(3):
        e = []
        for s in (+1, -1):
            x = lmp.numpy.extract_atom("x")
            x[np.array(lmp.numpy.extract_atom("id")) == tag, a] += s * h
            lmp.command("run 0")
            e.append(lmp.extract_fix("c", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR))
            x = lmp.numpy.extract_atom("x")
            x[np.array(lmp.numpy.extract_atom("id")) == tag, a] -= s * h
        grad[a] = (e[0] - e[1]) / (2 * h)
    np.testing.assert_allclose(-grad, fc[k], rtol=1e-6, atol=1e-8)
    lmp.close()
