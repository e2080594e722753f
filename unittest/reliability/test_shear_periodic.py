"""Homogeneous shear through periodic boundaries: fix deform <tilt> erate remap v.

A periodic simple-cubic block, G fixed, u = 0 (no pressure), velocity ramp v_a =
gamma_dot b along the gradient direction b, and fix deform <ab> erate gamma_dot remap v,
which shifts v of ghost atoms across the periodic b boundary by the box velocity
(LAMMPS) and, with this package, vest too (the full-step velocity pair_style asph
uses). The atoms also drift along b, so that atoms cross the periodic boundary, where
LAMMPS shifts their v. Every atom then sees the same neighbourhood: S must be the same
in every layer (up to LAMMPS' lag of the box by a step, see check_uniform), and S_ab = mu
gamma (the stress of the Jaumann rate at small strain) to 0.5 %.
Checked for xy, xz, yz, on 1, 2 and 4 ranks, newton on and off. And the affine
velocity gradient test of physics/test_kinematics.py through the periodic images: L = A
and drho/dt = -rho tr(A) at every atom of a periodic block under fix deform remap v.

Catches: the ghosts' vest not shifted by the box velocity (the layers next to the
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


@pytest.mark.parametrize("tilt", ["xy", "xz", "yz"])
def test_periodic_shear_uniform(tmp_path, tilt):
    S, x, _ = shear(tmp_path, tilt)
    check_uniform(S, tilt)


@pytest.mark.parametrize("np_,newton", [(2, "on"), (2, "off"), (4, "on")])
def test_periodic_shear_ranks(tmp_path, np_, newton):
    """xy on 2 and 4 ranks, newton on and off: uniform, and the 1-rank state to round-off"""
    S1, x1, _ = shear(tmp_path, "xy")
    S, x, _ = shear(tmp_path, "xy", np_, newton)
    check_uniform(S, "xy")
    assert np.abs(S - S1).max() < 1e-10 * MU, np.abs(S - S1).max()
    assert np.abs(x - x1).max() < 1e-10, np.abs(x - x1).max()


AFFINE = r'''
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
pair_coeff 1 1 4.5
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
