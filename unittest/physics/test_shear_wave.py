"""A standing shear wave in a periodic block: v_y = A sin(k x) oscillates as cos(w t)
with w = c_s k, c_s = sqrt(mu_s / rho), the transverse speed of linear elasticity
(eq. 14: the Jaumann rate of S from the velocity gradient, eq. 2: the force from S).
No pressure (u = 0), so only the shear modulus acts."""

import numpy as np
import pytest

from asph_testutil import new_lammps

MASS, SHEAR, G = 1.061, 100.0, 0.8


def quarter_period(nx, precision=None, dt=0.004, A=0.01, ny=6, nz=6):
    """Time of the first zero of a(t) = sum v_y sin(k x), k = 2 pi / nx, linearly
    interpolated. precision None: the default (double)."""
    prec = f" precision {precision}" if precision else ""
    lmp = new_lammps()
    lmp.commands_string(f"""units micro
atom_style asph
atom_modify map array
boundary p p p
comm_modify vel yes
lattice sc 1.0
region box block 0 {nx} 0 {ny} 0 {nz}
create_box 1 box
create_atoms 1 box
mass 1 {MASS}
asph_shape all {G} {G} {G} 0 0 0 rho {MASS} u 0
pair_style asph shear {SHEAR}{prec}
pair_coeff 1 1 {3.5 / G}
fix int all asph
timestep {dt}
thermo_style custom step
thermo 0
""")
    k = 2 * np.pi / nx
    x = np.array(lmp.numpy.extract_atom("x"))
    v = np.zeros_like(x)
    v[:, 1] = A * np.sin(k * x[:, 0])
    lmp.numpy.extract_atom("v")[:] = v
    lmp.command("run 0")

    def amp():
        x = np.array(lmp.numpy.extract_atom("x"))
        v = np.array(lmp.numpy.extract_atom("v"))
        return float((v[:, 1] * np.sin(k * x[:, 0])).sum())

    a0, t, prev = amp(), 0.0, None
    for _ in range(2000):
        lmp.command("run 1 pre no post no")
        t += dt
        a = amp()
        if a <= 0.0:
            t0 = t - dt * a / (a - prev)
            break
        prev = a
    else:
        raise AssertionError("no zero crossing")
    lmp.close()
    assert a0 > 0
    return t0, k


# Catches: a shear stress that does not follow the velocity gradient (a wrong
# factor 2 in eq. 14's 2 mu_s D, the deviatoric part, the Jaumann terms), a force
# from S with a wrong sign or factor (eq. 2), and a longitudinal modulus where the
# shear one belongs (c_L = sqrt(4/3) c_s, 15 % off). The wide kernel (radius 4.3 um
# here) smooths the wave: the speed is low by an error that falls like k^2, so the
# test takes two wavelengths and checks that too.
@pytest.mark.parametrize("prec", ["double", "mixed"])
def test_shear_wave_speed(prec):
    c_s = np.sqrt(SHEAR / MASS)
    errs = []
    for nx in (16, 32):
        t0, k = quarter_period(nx, prec)
        c = np.pi / (2 * t0 * k)
        errs.append(c / c_s - 1)
        print(f"shear wave, wavelength {nx} um: c = {c:.5g}, c_s = sqrt(mu/rho) = "
              f"{c_s:.5g}, error {errs[-1]:.3g}")
    print(f"error ratio (k^2: 4) {errs[0] / errs[1]:.3g}")
    assert abs(errs[1]) < 0.03
    assert 3.0 < errs[0] / errs[1] < 5.0
    assert abs((1 + errs[1]) / np.sqrt(4.0 / 3.0) - 1) > 0.1
