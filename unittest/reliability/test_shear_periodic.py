"""Homogeneous shear through periodic boundaries: fix deform <tilt> erate remap v.

A periodic simple-cubic block, G fixed, u = 0 (no pressure), velocity ramp v_a =
gamma_dot b along the gradient direction b, and fix deform <ab> erate gamma_dot remap v,
which shifts v of ghost atoms across the periodic b boundary by the box velocity
(LAMMPS) and, with this package, vest too (the full-step velocity pair_style asph
uses). The atoms also drift along b, so that atoms cross the periodic boundary, where
LAMMPS shifts their v. Every atom then sees the same neighbourhood: S must be the same
in every layer (up to LAMMPS' lag of the box by a step, see check_uniform), and S_ab = mu
gamma (the stress of the Jaumann rate at small strain) to 0.5 %.
Checked for xy, xz, yz, each on 1, 2 and 4 ranks, newton on and off. And the kinematics
tests of physics/test_kinematics.py through the periodic images, at every atom of a
periodic block under fix deform remap v: the affine velocity gradient (L = A, drho/dt =
-rho tr(A)), the Jaumann rotation of a pre-stress (in simple shear, S = exp(W t) S0
exp(-W t)) with G following F, and G under uniform compression.

Catches: the ghosts' vest not shifted by the box velocity (in every test here) (the layers next to the
periodic boundary see a velocity jump of gamma_dot L: S_xy/mu -0.142 there against
+0.057 inside), an atom's vest not shifted when it crosses the boundary."""

import json
import os

import numpy as np
import pytest

from asph_testutil import run_python

MU, RATE, DT, STEPS = 100.0, 2.5, 0.004, 6
# the block: the gradient direction has 24 sites, the others 12
SHAPES = {"xy": ("0 12 0 24 0 12", "vx", "y", 1), "xz": ("0 12 0 12 0 24", "vx", "z", 2),
          "yz": ("0 12 0 12 0 24", "vy", "z", 2)}

DRIVER = r'''
import json, numpy as np, asphtribo
lmp = asphtribo.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
lmp.commands_string("""units micro
atom_style asph
atom_modify map array
boundary p p p
newton {newton}
comm_modify vel yes
lattice sc 1.0
region box prism {extent} 0 0 0
create_box 1 box
create_atoms 1 box
mass 1 1.061
asph_shape all 0.8 0.8 0.8 0 0 0 rho 1.061 u 0
pair_style asph shear {mu}
pair_coeff 1 1 4.5
neighbor 0.6 bin
neigh_modify every 1 delay 0 check yes
velocity all ramp {comp} 0 {vtop} {grad} 0 {length} units box
velocity all set {drift} units box sum yes
fix d all deform 1 {tilt} erate {rate} remap v
fix int all asph G fixed
timestep {dt}
run {steps}""")
S = np.array(lmp.gather_atoms("smd_stress", 1, 6)).reshape(-1, 6)
x = np.array(lmp.gather_atoms("x", 1, 3)).reshape(-1, 3)
x0 = np.array(lmp.gather_atoms("x0", 1, 3)).reshape(-1, 3)
lo, hi, xy, yz, xz, _, _ = lmp.extract_box()
if lmp.extract_setting("world_rank") == 0:
    json.dump({{"S": S.tolist(), "x": x.tolist(), "x0": x0.tolist(), "lo": lo,
               "tilt": [xy, xz, yz]}},
              open("out.json", "w"))
'''


def shear(tmp_path, tilt, np_=1, newton="on"):
    extent, comp, grad, gdim = SHAPES[tilt]
    length = 24
    drift = {"y": "NULL -3.0 NULL", "z": "NULL NULL -3.0"}[grad]    # the layer at 0 crosses
    d = tmp_path / f"{tilt}-{np_}-{newton}"
    d.mkdir()
    code = DRIVER.format(newton=newton, extent=extent, mu=MU, comp=comp, vtop=RATE * length,
                         grad=grad, length=length, drift=drift, tilt=tilt, rate=RATE, dt=DT,
                         steps=STEPS)
    p = run_python(code, np=np_, cwd=str(d))
    assert p.returncode == 0, p.out[-3000:]
    out = json.load(open(os.path.join(d, "out.json")))
    # by lattice site (create_atoms numbers the atoms rank by rank)
    x0 = np.array(out["x0"])
    order = np.lexsort((x0[:, 0], x0[:, 1], x0[:, 2]))
    return np.array(out["S"])[order], np.array(out["x"])[order], out


VOIGT = {"xy": 3, "xz": 4, "yz": 5}


def check_uniform(S, tilt):
    gamma = RATE * DT * STEPS
    k = VOIGT[tilt]
    mean = S[:, k].mean()
    spread = np.abs(S - S.mean(axis=0)).max()
    # every atom the same, up to LAMMPS' own lag of the box: fix deform moves the box at
    # the end of a step, so the images across the periodic boundary are placed with the
    # tilt of the step before, (gamma_dot L dt)^2 in the velocity gradient of the
    # layers next to the boundary (1e-4, 3e-5, 8e-6 relative at dt 0.004, 0.002, 0.001):
    # 1.5e-4 of mu gamma here; a ghost vest without the box velocity gives 3
    assert spread < 1e-3 * MU * gamma, f"{tilt}: S differs between atoms by {spread:.3g} " \
        f"(S_{tilt}/mu from {S[:, k].min() / MU:.4g} to {S[:, k].max() / MU:.4g})"
    # mu gamma; the pair's velocity gradient of the lattice is 0.9998 of the ramp's here
    # (the sums of the truncated kernel over the lattice), S_ab/(mu gamma) 0.9992
    assert 0.995 * MU * gamma < mean < 1.0 * MU * gamma, (tilt, mean / (MU * gamma))
    return mean


_ONE_RANK = {}     # the 1-rank run of each tilt, shared by the tests of this file


def shear_one_rank(tmp_path, tilt):
    if tilt not in _ONE_RANK:
        _ONE_RANK[tilt] = shear(tmp_path, tilt)
    return _ONE_RANK[tilt]


@pytest.mark.parametrize("tilt", ["xy", "xz", "yz"])
def test_periodic_shear_uniform(tmp_path, tilt):
    S, x, _ = shear_one_rank(tmp_path, tilt)
    check_uniform(S, tilt)


# each tilt on 2 and 4 ranks, and newton on and off, across the four
@pytest.mark.parametrize("tilt,np_,newton", [
    ("xy", 2, "on"), ("xy", 2, "off"), ("xy", 4, "on"),
    ("xz", 2, "on"), ("xz", 4, "off"), ("yz", 2, "off"), ("yz", 4, "on")])
def test_periodic_shear_ranks(tmp_path, tilt, np_, newton):
    """uniform on 2 and 4 ranks, newton on and off, and the 1-rank state to round-off"""
    S1, x1, _ = shear_one_rank(tmp_path, tilt)
    S, x, _ = shear(tmp_path, tilt, np_, newton)
    check_uniform(S, tilt)
    assert np.abs(S - S1).max() < 1e-10 * MU, np.abs(S - S1).max()
    assert np.abs(x - x1).max() < 1e-10, np.abs(x - x1).max()


# the child scripts' periodic 12^3 block with a stress-free pair (u = 0, shear 0, no
# viscosity), up to its pair_coeff
PERIODIC_BLOCK = r'''
import json, numpy as np, asphtribo
from lammps import LMP_STYLE_ATOM, LMP_TYPE_ARRAY
lmp = asphtribo.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
lmp.commands_string("""units micro
atom_style asph
atom_modify map array
boundary p p p
comm_modify vel yes
lattice sc 1.0
region box prism 0 12 0 12 0 12 0 0 0
create_box 1 box
create_atoms 1 box
mass 1 1.061
asph_shape all 0.8 0.8 0.8 0 0 0 rho 1.061 u 0
pair_style asph shear 0 alpha_Pi 0 beta_Pi 0
'''


AFFINE = PERIODIC_BLOCK + r'''pair_coeff 1 1 4.5
neigh_modify every 1 delay 0 check yes
fix int all asph G fixed
timestep 0.001""")
A = np.array({A})
x = lmp.numpy.extract_atom("x")
lmp.numpy.extract_atom("v")[:] = (x - 6.0) @ A.T
lmp.commands_string("""fix d all deform 1 x erate {a00} y erate {a11} z erate {a22} xy erate {a01} xz erate {a02} yz erate {a12} remap v
run 1""")
order = np.argsort(np.array(lmp.numpy.extract_atom("id")))
L = np.array(lmp.numpy.extract_fix("int", LMP_STYLE_ATOM, LMP_TYPE_ARRAY))[order]
drho = np.array(lmp.numpy.extract_atom("drho"))[order]
json.dump({{"L": L.tolist(), "drho": drho.tolist()}}, open("out.json", "w"))
'''


def test_affine_velocity_gradient_periodic(tmp_path):
    """an affine velocity field v = A x through every periodic boundary (fix deform
    remap v with the box rates of A, upper triangular as LAMMPS' box): L = A and
    drho/dt = -rho tr(A) at every atom, the boundary layers included (the bulk test of
    physics/test_kinematics.py, here with images)"""
    A = [[0.1, 0.2, -0.05], [0.0, 0.05, 0.1], [0.0, 0.0, -0.25]]
    code = AFFINE.format(A=A, a00=A[0][0], a11=A[1][1], a22=A[2][2], a01=A[0][1],
                         a02=A[0][2], a12=A[1][2])
    p = run_python(code, cwd=str(tmp_path))
    assert p.returncode == 0, p.out[-3000:]
    out = json.load(open(tmp_path / "out.json"))
    L = np.array(out["L"]).reshape(-1, 3, 3)
    A = np.array(A)
    err = np.abs(L - A).max() / np.abs(A).max()
    err_rho = np.abs(np.array(out["drho"]) + 1.061 * np.trace(A)).max() / \
        (1.061 * abs(np.trace(A)))
    # the kernel sums over the lattice give 2-4e-4 inside; LAMMPS places the images with
    # the box of the step before (first order in dt here, where the box also stretches:
    # 1.3e-3 at dt 0.001, 7.8e-4 at 0.0005); ghosts' vest without the box velocity: 3.8
    assert err < 3e-3 and err_rho < 5e-3, (err, err_rho)


# The stress and kernel rate tests of physics/test_kinematics.py (free blocks, checked
# in the bulk), here in a periodic block whose flow runs through the periodic images
# (fix deform remap v with the box rate of the flow): every atom, the layers next to
# the boundary included, must give the analytic answer. No force acts (u = 0 at the
# start, shear 0, no viscosity; a uniform S and p give no force on a lattice).
RATES = PERIODIC_BLOCK + r'''pair_coeff 1 1 {cut}
neigh_modify every 1 delay 0 check yes
fix int all asph
timestep {dt}""")
nl = lmp.extract_global("nlocal")
lmp.numpy.extract_atom("smd_data_9")[:] = np.tile(np.array({G0}).ravel(), (nl, 1))
lmp.numpy.extract_atom("smd_stress")[:] = np.tile(np.array({S0}), (nl, 1))
x = lmp.numpy.extract_atom("x")
lmp.numpy.extract_atom("v")[:] = (x - 6.0) @ np.array({A}).T
lmp.commands_string("""fix d all deform 1 {deform} remap v
run {steps}""")
order = np.argsort(np.array(lmp.numpy.extract_atom("id")))
out = {{k: np.array(lmp.numpy.extract_atom(k))[order].tolist()
       for k in ("smd_data_9", "smd_stress", "rho", "f")}}
json.dump(out, open("out.json", "w"))
'''


def rates_periodic(tmp_path, A, deform, G0, S0, T, dt, cut):
    code = RATES.format(cut=cut, dt=dt, G0=np.asarray(G0).tolist(), S0=list(S0),
                        A=np.asarray(A).tolist(), deform=deform, steps=int(round(T / dt)))
    p = run_python(code, cwd=str(tmp_path))
    assert p.returncode == 0, p.out[-3000:]
    out = json.load(open(tmp_path / "out.json"))
    return {k: np.array(v) for k, v in out.items()}


def sqrtm_spd(M):
    w, V = np.linalg.eigh(M)
    return V @ np.diag(np.sqrt(w)) @ V.T


def rotation(axis, t):
    c, s = np.cos(t), np.sin(t)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    R = np.eye(3)
    R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
    return R


def unvoigt(s):
    s = np.asarray(s)
    return np.stack([s[..., [0, 3, 4]], s[..., [3, 1, 5]], s[..., [4, 5, 2]]], axis=-2)


def test_jaumann_simple_shear_periodic(tmp_path):
    """simple shear v_x = gamma_dot (y - 6) through the periodic y boundary (fix deform xy
    erate remap v): L = A is constant (A^2 = 0), its spin W = (A - A^T)/2, so the
    Jaumann rate turns a pre-stress as S(t) = exp(W t) S0 exp(-W t), a rotation by
    -gamma/2 about z; G follows F = I + A t, G^2 = F^-T G0^2 F^-1. At every atom."""
    rate, T, dt = 1.0, 0.4, 0.01
    S0 = 1e-3 * np.array([[1.0, 0.3, 0.2], [0.3, -0.4, 0.1], [0.2, 0.1, -0.6]])
    Q = rotation(0, 0.3)
    G0 = Q @ np.diag([0.8, 0.7, 0.75]) @ Q.T     # anisotropic: G must turn with the flow
    A = np.zeros((3, 3))
    A[0, 1] = rate
    out = rates_periodic(tmp_path, A, f"xy erate {rate}", G0,
                         [S0[0, 0], S0[1, 1], S0[2, 2], S0[0, 1], S0[0, 2], S0[1, 2]],
                         T, dt, 5.6)
    S = unvoigt(out["smd_stress"])
    G = out["smd_data_9"].reshape(-1, 3, 3)
    R = rotation(2, -rate * T / 2)
    expect = R @ S0 @ R.T
    wrong = R.T @ S0 @ R
    scale = np.abs(S0).max()
    err = np.abs(S - expect).max() / scale
    err_wrong = np.abs(S - wrong).max() / scale
    err_still = np.abs(S - S0).max() / scale
    Fi = np.linalg.inv(np.eye(3) + A * T)
    G_exact = sqrtm_spd(Fi.T @ G0 @ G0 @ Fi)
    err_G = np.abs(G - G_exact).max() / np.abs(G0).max()
    print(f"S: {err:.3g} (reversed {err_wrong:.3g}, unrotated {err_still:.3g}); "
          f"G: {err_G:.3g}; |f| {np.abs(out['f']).max():.3g}")
    # measured: S 2.6e-5, G 3.7e-5; ghosts without the box velocity in their vest (the
    # package before it shifted vest): S 0.74, G 0.65
    assert err < 2e-3 and err_wrong > 0.2 and err_still > 0.2, (err, err_wrong, err_still)
    assert err_G < 2e-3, err_G
    # tr A = 0: rho stays; measured 6e-5 relative at most (the layers next to the y
    # boundary: LAMMPS' lag of the box by a step, 5.5e-6 and 3.0e-6 at dt 0.01 and 0.005
    # in their mean; the pair's divergence of the sheared lattice inside)
    rho = out["rho"]
    assert np.abs(rho / 1.061 - 1).max() < 1e-4, (rho.min(), rho.max())


def test_compression_G_periodic(tmp_path):
    """uniform compression v_z = a (z - 6) through the periodic z boundary (fix deform z
    erate a remap v: Lz = L0 (1 + a t), the atoms' path): G(t)^2 = F^-1 G0^2 F^-1 with
    F = diag(1, 1, 1 + a t), rho = rho0 / (1 + a t), at every atom"""
    a, T, dt = -0.5, 0.1, 0.002
    Q = rotation(2, 0.5) @ rotation(0, 0.4)
    G0 = Q @ np.diag([0.8, 0.75, 0.66]) @ Q.T
    A = np.zeros((3, 3))
    A[2, 2] = a
    out = rates_periodic(tmp_path, A, f"z erate {a}", G0, [0] * 6, T, dt, 5.4)
    G = out["smd_data_9"].reshape(-1, 3, 3)
    Fi = np.diag([1.0, 1.0, 1.0 / (1.0 + a * T)])
    G_exact = sqrtm_spd(Fi @ G0 @ G0 @ Fi)
    err = np.abs(G - G_exact).max() / np.abs(G0).max()
    err_rho = np.abs(out["rho"] / (1.061 / (1 + a * T)) - 1).max()
    grow = G[:, 2, 2] / G0[2, 2]
    print(f"G_33/G0_33 {grow.min():.6f}..{grow.max():.6f} (F: {G_exact[2, 2] / G0[2, 2]:.6f}); "
          f"|G - G_exact|/|G0| = {err:.3g}; rho {err_rho:.3g}")
    assert np.all(grow > 1.04)
    # measured: 1.7e-5 inside (the lattice sums of the kernel), 1.9e-4 in the layers next
    # to the z boundary, 8.7e-5 there at dt 0.001 (LAMMPS places the images with the box
    # of the step before: first order in dt where the box stretches); ghosts without the
    # box velocity in their vest (the package before it shifted vest): 0.13
    assert err < 3e-4 and err_rho < 3e-4, (err, err_rho)
