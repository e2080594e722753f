"""Conservation laws of pair_style asph + fix asph (doc/model.md sections 3-4):
linear momentum to round-off, total energy E = sum m (v^2/2 + u) with an error
of the integrator only (shrinking like dt^2), and an artificial viscosity that
turns kinetic into internal energy (the Pi sign erratum of eq. 2-3). Each in both
precisions (pair_style asph ... precision double|mixed): the same bounds hold for
mixed (doc/pair_asph.md, Precision)."""

import numpy as np
import pytest

from asph_testutil import TEST_ISA, free_block, new_lammps

MASS = 1.061      # pg; spacing 1 um, so rho = MASS
MASS2 = 2.3       # the second atom type's mass (two_masses)
FIX = "int"
PREC = pytest.mark.parametrize("prec", ["double", "mixed"])


def block(n=(6, 6, 6), g=0.8, pair="shear 100", u0=10.0, vamp=0.5, seed=1, perturb=0.0,
          extra="", prec="double", two_masses=False):
    """A simple-cubic block with G = g I (optionally perturbed per atom, rotated and
    anisotropic), rho = MASS, u = u0, random velocities of rms vamp; two_masses: half
    the atoms (at random) of type 2, mass MASS2."""
    lmp = new_lammps()
    setup = free_block(n, MASS)
    if two_masses:
        setup = setup.replace("create_box 1 box", "create_box 2 box") + \
            f"mass 2 {MASS2}\nset type 1 type/fraction 2 0.5 4711\n"
    lmp.commands_string(f"""{setup}pair_style asph {pair} precision {prec} isa {TEST_ISA}
pair_coeff * * {3.5 / (g * (1 - 3 * perturb))}
fix {FIX} all asph
{extra}""")
    rng = np.random.default_rng(seed)
    nl = lmp.extract_global("nlocal")
    G = np.tile(g * np.eye(3), (nl, 1, 1))
    if perturb:
        for k in range(nl):
            a = rng.normal(0, perturb, (3, 3))
            G[k] += g * 0.5 * (a + a.T)
    lmp.numpy.extract_atom("smd_data_9")[:] = G.reshape(nl, 9)
    lmp.numpy.extract_atom("rho")[:] = MASS
    lmp.numpy.extract_atom("esph")[:] = u0
    lmp.numpy.extract_atom("v")[:] = rng.normal(0.0, vamp, (nl, 3))
    return lmp


def masses(lmp):
    """per-atom masses (per-type masses of the atoms' types)"""
    m = np.array(lmp.numpy.extract_atom("mass"))
    return m[np.array(lmp.numpy.extract_atom("type"))]


def momentum(lmp):
    return (masses(lmp)[:, None] * np.array(lmp.numpy.extract_atom("v"))).sum(0)


def energies(lmp):
    """(internal, kinetic, total) from fix asph's vector, checked against numpy."""
    e = [lmp.extract_fix(FIX, 0, 1, k) for k in range(3)]
    v = np.array(lmp.numpy.extract_atom("v"))
    u = np.array(lmp.numpy.extract_atom("esph"))
    m = masses(lmp)
    assert np.isclose(e[0], (m * u).sum(), rtol=1e-12)
    assert np.isclose(e[1], 0.5 * (m[:, None] * v * v).sum(), rtol=1e-12)
    return e


# Catches: pair forces that are not equal and opposite (a wrong j-side sign or
# factor, e.g. m_i m_j A g on i but m_j^2 A g on j; a j side skipped or counted twice
# with newton on/off). Two atom types of different mass, so that a mass in the wrong
# place breaks the balance (with one mass m_i m_j = m_j^2), and per-atom different G,
# so that every pair term differs. (Which gradient is used, one-sided or averaged,
# test_pair_reference.py checks.)
@PREC
def test_momentum_conserved(prec):
    lmp = block(perturb=0.1, extra="timestep 0.01", prec=prec, two_masses=True)
    lmp.command("run 0")
    types = np.array(lmp.numpy.extract_atom("type"))
    assert 0.3 < (types == 2).mean() < 0.7
    p0 = momentum(lmp)
    scale = (masses(lmp)[:, None] * np.abs(np.array(lmp.numpy.extract_atom("v")))).sum()
    f = np.array(lmp.numpy.extract_atom("f"))
    assert np.abs(f).max() > 1.0                      # there are forces to balance
    lmp.command("run 50")
    drift = np.abs(momentum(lmp) - p0).max() / scale
    print(f"momentum drift after 50 steps: {drift:.3g} of sum |m v|")
    assert drift < 1e-13
    lmp.close()


def energy_error(dt, T=0.4, prec="double"):
    lmp = block(extra=f"timestep {dt}", prec=prec)
    lmp.command("run 0")
    E0 = energies(lmp)[2]
    lmp.command(f"run {int(round(T / dt))}")
    E1 = energies(lmp)[2]
    lmp.close()
    return abs(E1 - E0) / E0


# Catches: an energy equation that does not match the momentum equation (e.g. the
# Pi sign fixed in one and not the other, or du evaluated with other velocities than
# the forces), which gives an error that does not shrink with dt; and an integrator
# of first order (error ratio 2 instead of 4).
@PREC
def test_energy_error_shrinks_like_dt2(prec):
    e1, e2 = energy_error(0.01, prec=prec), energy_error(0.005, prec=prec)
    print(f"|dE/E| at dt = 0.01: {e1:.3g}, at dt = 0.005: {e2:.3g}, ratio {e1 / e2:.3f}")
    assert e1 < 1e-5
    assert 3.3 < e1 / e2 < 5.0


# Catches: the paper's "+Pi_ij" (anti-dissipative: kinetic energy would grow and u
# fall below zero) and a viscous heating that does not balance the viscous work.
# Two blocks approaching each other; no elasticity, no pressure at the start (u = 0),
# so the viscosity alone acts until heating makes u > 0.
@PREC
def test_viscosity_turns_kinetic_into_internal_energy(prec):
    lmp = block(n=(6, 6, 7), pair="shear 0", u0=0.0, vamp=0.0, extra="timestep 0.002",
                prec=prec)
    x = np.array(lmp.numpy.extract_atom("x"))
    v = lmp.numpy.extract_atom("v")
    upper = x[:, 2] > 3.0
    v[:, 2] = np.where(upper, -1.0, 1.0)    # approach at 2 um/us
    lmp.command("run 0")
    U0, K0, E0 = energies(lmp)
    lmp.command("run 250")
    U1, K1, E1 = energies(lmp)
    u = np.array(lmp.numpy.extract_atom("esph"))
    dK, dU = K1 - K0, U1 - U0
    print(f"K {K0:.6g} -> {K1:.6g}, U {U0:.6g} -> {U1:.6g}, dK + dU = {dK + dU:.3g}")
    assert dK < -0.05 * K0                       # dissipation happened
    assert abs(dK + dU) < 1e-3 * abs(dK)         # ... into internal energy
    assert u.min() >= 0.0
    lmp.close()


# Catches: the printed eq. 12 switch with anisotropic kernels, which can move energy from
# u back into kinetic energy (asph_math.h, "dissipative form"); the default `visc
# dissipative` must never do so. h_cr = 1 makes p = 0 and shear 0 removes elasticity, so
# the viscosity is the only force: kinetic energy may only fall, step by step, and u only
# rise. The kernels are rotated and anisotropic, with random relative velocities.
@PREC
def test_dissipative_viscosity_never_heats_kinetic_energy_with_anisotropic_G(prec):
    lmp = block(n=(5, 5, 5), g=0.8, pair="shear 0 h_cr 1.0", u0=0.0, vamp=1.0, seed=3,
                extra="timestep 0.002", prec=prec)
    nl = lmp.extract_global("nlocal")
    T = rotation(10.0, 25.0, 60.0)
    G = T.T @ np.diag([0.8, 0.8, 0.4]) @ T
    lmp.numpy.extract_atom("smd_data_9")[:] = np.tile(G.ravel(), (nl, 1))
    lmp.command("pair_coeff 1 1 9.0")
    lmp.command("run 0")
    K = [energies(lmp)[1]]
    E0 = energies(lmp)[2]
    for _ in range(40):
        lmp.command("run 5 pre no post no")
        K.append(energies(lmp)[1])
    E1 = energies(lmp)[2]
    dK = np.diff(K)
    print(f"K {K[0]:.6g} -> {K[-1]:.6g}, largest step increase {dK.max():.3g}, dE {E1 - E0:.3g}")
    assert K[-1] < 0.9 * K[0]                   # the viscosity acted
    assert dK.max() <= 1e-9 * K[0]              # and never gave energy back
    assert abs(E1 - E0) < 1e-3 * (K[0] - K[-1])
    assert np.array(lmp.numpy.extract_atom("esph")).min() >= 0.0
    lmp.close()


def rotation(phi, psi, theta):
    """T of eq. 9 with doc/model.md section 7's erratum, angles in degrees (T = Rx(theta) Ry(psi) Rz(phi))."""
    f, p, t = np.radians([phi, psi, theta])
    rz = np.array([[np.cos(f), np.sin(f), 0], [-np.sin(f), np.cos(f), 0], [0, 0, 1]])
    ry = np.array([[np.cos(p), 0, -np.sin(p)], [0, 1, 0], [np.sin(p), 0, np.cos(p)]])
    rx = np.array([[1, 0, 0], [0, np.cos(t), np.sin(t)], [0, -np.sin(t), np.cos(t)]])
    return rx @ ry @ rz
