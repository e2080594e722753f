"""Kinematics of pair_style asph + fix asph in imposed velocity fields, compared
with closed forms in the bulk of a block (atoms whose kernel ellipsoid lies inside
the block), doc/model.md sections 3, 5, 6:
  - affine v = A x: L = A (eq. 5), drho/dt = -rho tr(A) (eq. 1, sign erratum);
  - uniform compression along z: G(t)^2 = F^-T G0^2 F^-1 (eq. 4-6), G_33 grows;
  - rigid rotation of a pre-stressed body: S rotates as Q S Q^T (eq. 14, Jaumann).
In the last two no force acts (p = 0, shear 0, no viscosity; S tiny), so every
particle keeps its velocity and the deformation gradient is F(t) = I + A t."""

import numpy as np
import pytest
from lammps import LMP_STYLE_ATOM, LMP_TYPE_ARRAY

from asph_testutil import TEST_ISA, free_block, new_lammps

MASS = 1.061      # pg; lattice spacing 1 um, so rho = MASS
FIX = "int"
KINEMATIC = "shear 0 alpha_Pi 0 beta_Pi 0"    # no force at all when u = 0 and S = 0


# each test in both precisions; the bounds are those of double (doc/pair_asph.md)
PREC = pytest.mark.parametrize("prec", ["double", "mixed"])


def block(n, G0, cut, pair=KINEMATIC, dt=0.01, S0=None, prec="double"):
    lmp = new_lammps()
    lmp.commands_string(f"""{free_block(n, MASS)}pair_style asph {pair} precision {prec} isa {TEST_ISA}
pair_coeff 1 1 {cut}
fix {FIX} all asph
timestep {dt}
""")
    nl = lmp.extract_global("nlocal")
    lmp.numpy.extract_atom("smd_data_9")[:] = np.tile(np.asarray(G0).ravel(), (nl, 1))
    lmp.numpy.extract_atom("rho")[:] = MASS
    lmp.numpy.extract_atom("esph")[:] = 0.0
    if S0 is not None:
        lmp.numpy.extract_atom("smd_stress")[:] = np.tile(voigt(S0), (nl, 1))
    return lmp


def by_id(lmp, name, fix=False):
    """a per-atom array (atom property or fix asph's L) in atom-ID order: LAMMPS
    sorts atoms spatially at setup, so local indices change across a run"""
    order = np.argsort(np.array(lmp.numpy.extract_atom("id")))
    if fix:
        arr = lmp.numpy.extract_fix(FIX, LMP_STYLE_ATOM, LMP_TYPE_ARRAY)
    else:
        arr = lmp.numpy.extract_atom(name)
    return np.array(arr)[order]


def set_by_id(lmp, name, values, cols=None):
    ids = np.array(lmp.numpy.extract_atom("id"))
    arr = lmp.numpy.extract_atom(name)
    if cols is None:
        arr[:] = values[ids - 1]
    else:
        arr[:, cols] = values[ids - 1]


def voigt(S):
    return np.array([S[0, 0], S[1, 1], S[2, 2], S[0, 1], S[0, 2], S[1, 2]])


def unvoigt(s):
    s = np.asarray(s)
    return np.stack([s[..., [0, 3, 4]], s[..., [3, 1, 5]], s[..., [4, 5, 2]]], axis=-2)


def sqrtm_spd(M):
    w, V = np.linalg.eigh(M)
    return V @ np.diag(np.sqrt(w)) @ V.T


def bulk(x, n, margin):
    """atoms at least `margin` from every face of the [0, n-1]^3 block"""
    return np.all((x >= margin) & (x <= n - 1 - margin), axis=1)


def rotation_z(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


# Catches: a transposed L (dv_b/dx_a), a wrong sign or a missing m_j/rho_j in eq. 5,
# and the continuity sign of the print (eq. 1: drho/dt = +rho tr(A)).
@PREC
def test_affine_velocity_gradient_and_continuity(prec):
    n, g = 14, 0.8
    lmp = block(n, g * np.eye(3), 3.5 / g, prec=prec)
    A = np.array([[0.1, 0.2, -0.05], [-0.3, 0.05, 0.1], [0.02, 0.2, -0.25]])
    x = by_id(lmp, "x")
    set_by_id(lmp, "v", (x - 6.5) @ A.T)
    lmp.command("run 0")
    L = by_id(lmp, None, fix=True).reshape(-1, 3, 3)
    drho = by_id(lmp, "drho")
    inner = bulk(x, n, 3.5 / g)
    assert inner.sum() >= 27
    err = np.abs(L[inner] - A).max() / np.abs(A).max()
    err_T = np.abs(L[inner] - A.T).max() / np.abs(A).max()
    err_rho = np.abs(drho[inner] + MASS * np.trace(A)).max() / (MASS * abs(np.trace(A)))
    print(f"bulk: |L - A|/|A| = {err:.3g}, |L - A^T|/|A| = {err_T:.3g}, "
          f"drho vs -rho tr(A): {err_rho:.3g}")
    assert err < 1e-3 and err_T > 0.1
    assert err_rho < 1e-3

    # uniform compression: density rises (the print's sign would lower it)
    set_by_id(lmp, "v", -0.1 * (x - 6.5))
    lmp.command("run 0")
    drho = by_id(lmp, "drho")
    assert np.all(drho[inner] > 0)
    assert np.allclose(drho[inner], 0.3 * MASS, rtol=1e-3)
    lmp.close()


# Catches: the sign of G L in eq. 4 (G_33 would fall), a G that does not follow
# the deformation (a rotated anisotropic G0, so that all of G is checked), and
# rho(t) = rho0 / det F. (Under this pure stretch a missing Gamma changes G only at
# second order in a t; the rotation test below catches that.)
@PREC
def test_uniform_compression_G(prec):
    n, a, T, dt = 14, -0.5, 0.1, 0.005
    Q = rotation_z(0.5) @ np.array([[1, 0, 0], [0, np.cos(0.4), -np.sin(0.4)],
                                    [0, np.sin(0.4), np.cos(0.4)]])
    G0 = Q @ np.diag([0.8, 0.75, 0.66]) @ Q.T
    lmp = block(n, G0, 5.4, dt=dt, prec=prec)
    x0 = by_id(lmp, "x")
    set_by_id(lmp, "v", a * (x0[:, 2] - 6.5), cols=2)
    lmp.command(f"run {int(round(T / dt))}")
    assert np.abs(np.array(lmp.numpy.extract_atom("f"))).max() == 0.0
    G = by_id(lmp, "smd_data_9").reshape(-1, 3, 3)
    rho = by_id(lmp, "rho")
    Fi = np.diag([1.0, 1.0, 1.0 / (1.0 + a * T)])
    G_exact = sqrtm_spd(Fi @ G0 @ G0 @ Fi)
    inner = bulk(x0, n, 5.4)
    assert inner.sum() >= 8
    err = np.abs(G[inner] - G_exact).max() / np.abs(G0).max()
    grow = G[inner][:, 2, 2] / G0[2, 2]
    print(f"G_33/G0_33 = {grow.mean():.6f} (F: {G_exact[2, 2] / G0[2, 2]:.6f}, "
          f"exp(-a t): {np.exp(-a * T):.6f}); |G - G_exact|/|G0| = {err:.3g}")
    assert np.all(grow > 1.04)
    assert err < 1e-4
    assert np.allclose(rho[inner], MASS / (1 + a * T), rtol=1e-4)
    lmp.close()


# Catches: the Jaumann term with the wrong sign (S turns backwards), vanishing
# (S stays put), or not of the form R S - S R (invariants change); and a missing
# Gamma in eq. 4 (an anisotropic G would turn at half the rate: |G - G_exact| ~ 2e-2).
# Straight-line motion v = w x (x - c): F = I + W t, so material lines turn by
# theta = atan(w t) and S(t) = Rz(theta) S0 Rz(theta)^T exactly.
@PREC
def test_jaumann_rigid_rotation(prec):
    n, w, T, dt = 13, 1.0, 0.5, 0.01
    S0 = 1e-3 * np.array([[1.0, 0.3, 0.2], [0.3, -0.4, 0.1], [0.2, 0.1, -0.6]])
    Q = np.array([[1, 0, 0], [0, np.cos(0.3), -np.sin(0.3)], [0, np.sin(0.3), np.cos(0.3)]])
    G0 = Q @ np.diag([0.8, 0.7, 0.75]) @ Q.T     # anisotropic: G must turn with the body
    lmp = block(n, G0, 5.6, dt=dt, S0=S0, prec=prec)
    x0 = by_id(lmp, "x")
    r = x0 - 6.0
    set_by_id(lmp, "v", w * np.stack([-r[:, 1], r[:, 0], 0 * r[:, 2]], axis=1))
    lmp.command(f"run {int(round(T / dt))}")
    S = unvoigt(by_id(lmp, "smd_stress"))
    G = by_id(lmp, "smd_data_9").reshape(-1, 3, 3)
    inner = bulk(x0, n, 5.0)
    assert inner.sum() >= 8
    theta = np.arctan(w * T)
    expect = rotation_z(theta) @ S0 @ rotation_z(theta).T
    wrong = rotation_z(-theta) @ S0 @ rotation_z(-theta).T
    scale = np.abs(S0).max()
    err = np.abs(S[inner] - expect).max() / scale
    err_wrong = np.abs(S[inner] - wrong).max() / scale
    err_still = np.abs(S[inner] - S0).max() / scale
    I2 = np.einsum("kab,kab->k", S[inner], S[inner])
    I3 = np.linalg.det(S[inner])
    dI2 = np.abs(I2 / np.sum(S0 * S0) - 1).max()
    dI3 = np.abs(I3 / np.linalg.det(S0) - 1).max()
    print(f"theta = {np.degrees(theta):.2f} deg: |S - Q S0 Q^T| = {err:.3g}, reversed "
          f"{err_wrong:.3g}, unrotated {err_still:.3g}; invariants {dI2:.3g}, {dI3:.3g}")
    assert err < 5e-3 and err_wrong > 0.3 and err_still > 0.3
    assert dI2 < 1e-4 and dI3 < 1e-4
    # G follows F = I + W t: G^2 = F^-T G0^2 F^-1 (the Gamma rotation of eq. 4-6)
    W = w * np.array([[0, -1, 0], [1, 0, 0], [0, 0, 0]])
    Fi = np.linalg.inv(np.eye(3) + W * T)
    G_exact = sqrtm_spd(Fi.T @ G0 @ G0 @ Fi)
    err_G = np.abs(G[inner] - G_exact).max() / np.abs(G0).max()
    print(f"|G - G_exact|/|G0| = {err_G:.3g}")
    assert err_G < 3e-3
    lmp.close()
