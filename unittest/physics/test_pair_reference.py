"""pair_style asph against a plain numpy transcription of doc/model.md sections 2-6 (written
here, independently of asph_math.h) for a small random cluster: two atom types
of different mass, per-atom different anisotropic G, rho, u, S and velocities,
approaching and separating pairs. Compared: f (eq. 2), drho/dt (eq. 1),
du/dt (eq. 3), L (eq. 5) after `run 0`, and dS/dt (eq. 14), dG/dt (eq. 4-6)
from one step of 1e-8.

Catches: any departure from the equations as documented, e.g. a kernel gradient
from one side only instead of the pair average, m_i where m_j belongs, c_i for
c_ij, the viscosity switch on v.eta instead of v.r, a Pi, continuity or Jaumann
sign as printed in the paper, Gamma from a wrong closed form."""

import math

import numpy as np
import pytest
from lammps import LMP_STYLE_ATOM, LMP_TYPE_ARRAY

from asph_testutil import TEST_ISA, new_lammps

ALPHA_W, H_CR, ALPHA_PI, BETA_PI, EPS, SHEAR = 0.1, 1.4, 2.0, 5.0, 0.01, 30.0
ETA_CUT = (math.log(1e6) / ALPHA_W) ** 0.25
MASSES = {1: 1.061, 2: 2.3}


def sym(S6):
    xx, yy, zz, xy, xz, yz = S6
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


def reference(x, v, m, rho, u, G, S, visc="dissipative"):
    n = len(x)
    norm = ALPHA_W ** 0.75 / (math.pi * math.gamma(0.75))

    def grad(Gk, r):
        eta = Gk @ r
        e2 = eta @ eta
        if e2 > ETA_CUT ** 2:
            return np.zeros(3), eta
        W = norm * np.linalg.det(Gk) * math.exp(-ALPHA_W * e2 * e2)
        return -4 * ALPHA_W * W * e2 * (Gk.T @ eta), eta

    p = (H_CR - 1) * rho * u
    c = np.sqrt(np.maximum(0, H_CR * p / rho))
    sig = [-p[i] * np.eye(3) + sym(S[i]) for i in range(n)]
    f, drho, du = np.zeros((n, 3)), np.zeros(n), np.zeros(n)
    L = np.zeros((n, 3, 3))
    qvisc = 0.0    # viscous heating sum_i m_i (du_i/dt)_Pi
    for i in range(n):
        for j in range(n):
            if i == j:
                continue
            r = x[i] - x[j]
            gi, eta_i = grad(G[i], r)
            gj, eta_j = grad(G[j], r)
            g = 0.5 * (gi + gj)
            vij = v[i] - v[j]
            Pi = 0.0
            # eq. 12 as printed (switch on v.r, signed mu), or the package's default
            # dissipative form (switch on v.grad W, -|mu|; doc/pair_asph.md)
            approach = vij @ r < 0 if visc == "paper" else vij @ g > 0
            if approach:
                cij = 0.5 * (c[i] + c[j])
                mu_i = vij @ eta_i / (eta_i @ eta_i + EPS ** 2)
                mu_j = vij @ eta_j / (eta_j @ eta_j + EPS ** 2)
                if visc != "paper":
                    mu_i, mu_j = -abs(mu_i), -abs(mu_j)
                Pi = 0.5 * ((-ALPHA_PI * cij * mu_i + BETA_PI * mu_i ** 2) / rho[i] +
                            (-ALPHA_PI * cij * mu_j + BETA_PI * mu_j ** 2) / rho[j])
            A = sig[i] / rho[i] ** 2 + sig[j] / rho[j] ** 2 - Pi * np.eye(3)
            f[i] += m[i] * m[j] * (A @ g)
            drho[i] += m[j] * vij @ g
            du[i] += -0.5 * m[j] * vij @ (A @ g)
            qvisc += 0.5 * m[i] * m[j] * Pi * (vij @ g)
            L[i] += (m[j] / rho[j]) * np.outer(v[j] - v[i], g)
    dS, dG = [], []
    for i in range(n):
        e, R = 0.5 * (L[i] + L[i].T), 0.5 * (L[i] - L[i].T)
        Si = sym(S[i])
        dS.append(2 * SHEAR * (e - np.trace(e) / 3 * np.eye(3)) + R @ Si - Si @ R)
        # Gamma antisymmetric with Gamma G + G Gamma = G L - L^T G: 3 unknowns
        Gi = G[i]
        basis = [np.array([[0, 1, 0], [-1, 0, 0], [0, 0, 0]]),
                 np.array([[0, 0, -1], [0, 0, 0], [1, 0, 0]]),
                 np.array([[0, 0, 0], [0, 0, 1], [0, -1, 0]])]
        up = lambda X: np.array([X[0, 1], X[0, 2], X[1, 2]])
        M = np.array([up(B @ Gi + Gi @ B) for B in basis]).T
        gam = np.linalg.solve(M, up(Gi @ L[i] - L[i].T @ Gi))
        Gam = sum(gk * B for gk, B in zip(gam, basis))
        dG.append(Gam @ Gi - Gi @ L[i])
    return f, drho, du, L, np.array(dS), np.array(dG), qvisc


def cluster(seed=3, n=7, lo=0.5, hi=1.0):
    rng = np.random.default_rng(seed)
    x = rng.uniform(0, 3.0, (n, 3))
    types = np.array([1 + k % 2 for k in range(n)])
    G = []
    for _ in range(n):
        Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        G.append(Q @ np.diag(rng.uniform(lo, hi, 3)) @ Q.T)
    S = rng.normal(0, 3.0, (n, 6))
    S[:, :3] -= S[:, :3].mean(1, keepdims=True)
    return dict(x=x, types=types, v=rng.normal(0, 2.0, (n, 3)), rho=rng.uniform(1, 2, n),
                u=rng.uniform(1, 5, n), G=np.array(G), S=S)


def lammps_rates(c, newton, visc="dissipative", prec="double"):
    lmp = new_lammps()
    lmp.commands_string(f"""units micro
atom_style asph
atom_modify map array
boundary s s s
newton {newton}
comm_modify vel yes
region box block -1 4 -1 4 -1 4
create_box 2 box
mass 1 {MASSES[1]}
mass 2 {MASSES[2]}
pair_style asph alpha_W {ALPHA_W} h_cr {H_CR} alpha_Pi {ALPHA_PI} beta_Pi {BETA_PI} eps {EPS} shear {SHEAR} visc {visc} precision {prec} isa {TEST_ISA}
pair_coeff * * 12.0
fix int all asph
timestep 1e-8
""")
    for k, (t, p) in enumerate(zip(c["types"], c["x"])):
        lmp.command(f"create_atoms {t} single {p[0]!r} {p[1]!r} {p[2]!r} units box")
    ids = np.array(lmp.numpy.extract_atom("id")) - 1
    for name, key in [("v", "v"), ("rho", "rho"), ("esph", "u"), ("smd_stress", "S")]:
        lmp.numpy.extract_atom(name)[:] = c[key][ids]
    lmp.numpy.extract_atom("smd_data_9")[:] = c["G"][ids].reshape(-1, 9)
    lmp.command("run 0")
    order = np.argsort(np.array(lmp.numpy.extract_atom("id")))
    get = lambda name: np.array(lmp.numpy.extract_atom(name))[order]
    out = dict(f=get("f"), drho=get("drho"), du=get("desph"),
               L=np.array(lmp.numpy.extract_fix("int", LMP_STYLE_ATOM, LMP_TYPE_ARRAY))[order])
    S0, G0 = get("smd_stress"), get("smd_data_9")
    lmp.command("run 1")
    # fix asph's cumulative viscous heating after one step: dt (q0 + q1)/2
    out["qvisc"] = lmp.extract_fix("int", 0, 1, 5) / 1e-8
    order = np.argsort(np.array(lmp.numpy.extract_atom("id")))
    out["dS"] = (np.array(lmp.numpy.extract_atom("smd_stress"))[order] - S0) / 1e-8
    out["dG"] = (np.array(lmp.numpy.extract_atom("smd_data_9"))[order] - G0) / 1e-8
    lmp.close()
    return out


# the rates' bound per precision: double's round-off, and float's per pair in mixed
# (measured: at most 3.3e-7; doc/pair_asph.md, Precision); dS and dG are differences
# over a step of 1e-8, whose own error is 1e-7 or less
RTOL = {"double": 1e-12, "mixed": 1e-6}


@pytest.mark.parametrize("prec", ["double", "mixed"])
@pytest.mark.parametrize("newton,visc", [("on", "dissipative"), ("off", "dissipative"),
                                         ("on", "paper"), ("off", "paper")])
def test_rates_match_model_equations(newton, visc, prec):
    c = cluster(lo=0.2)    # anisotropic enough for the two viscosity forms to differ
    m = np.array([MASSES[t] for t in c["types"]])
    f, drho, du, L, dS, dG, qvisc = reference(c["x"], c["v"], m, c["rho"], c["u"], c["G"],
                                              c["S"], visc)
    assert np.any([np.dot(c["v"][i] - c["v"][j], c["x"][i] - c["x"][j]) < 0
                   for i in range(7) for j in range(7)])
    # the two viscosity forms differ on this cluster, so each comparison is a real one
    other = reference(c["x"], c["v"], m, c["rho"], c["u"], c["G"], c["S"],
                      "paper" if visc != "paper" else "dissipative")
    assert np.abs(other[2] - du).max() > 1e-6 * np.abs(du).max()
    got = lammps_rates(c, newton, visc, prec)
    S6 = np.stack([dS[:, 0, 0], dS[:, 1, 1], dS[:, 2, 2], dS[:, 0, 1], dS[:, 0, 2],
                   dS[:, 1, 2]], axis=1)
    tol = RTOL[prec]
    for name, ref, tol in [("f", f, tol), ("drho", drho, tol), ("du", du, tol),
                           ("L", L.reshape(-1, 9), tol), ("dS", S6, 1e-6),
                           ("dG", dG.reshape(-1, 9), 1e-6)]:
        err = np.abs(got[name] - ref).max() / np.abs(ref).max()
        print(f"{name}: relative error {err:.3g}")
        assert err < tol, name
    # the viscous heating of pair asph (fix asph vector 6), heating in both forms
    assert qvisc > 0
    err = abs(got["qvisc"] - qvisc) / qvisc
    print(f"qvisc: {got['qvisc']:.10g} vs {qvisc:.10g}, relative error {err:.3g}")
    assert err < 1e-6
