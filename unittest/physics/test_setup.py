"""pair_style asph at run setup: the log of the largest kernel semi-axis and of the
neighbour counts (checked against numpy, on 1 and 2 ranks), the warning when the
pair cutoff truncates the kernel ellipsoid (doc/model.md section 2), and the material file
(potentials/SiO2_alpha.asph) giving the same model as the keywords."""

import os
import re

import numpy as np
import pytest

from asph_testutil import free_block, new_lammps, run_lmp

POT = os.path.join(os.environ.get("ASPHTRIBO_SOURCE", ""), "potentials", "SiO2_alpha.asph")
ETA_CUT = (np.log(1e6) / 0.1) ** 0.25        # default: W/W(0) = 1e-6 at alpha_W = 0.1


def script(cut, G="0.8 0.8 0.4", n=5):
    return f"""units micro
atom_style asph
boundary s s s
comm_modify vel yes
lattice sc 1.0
region box block 0 {n} 0 {n} 0 {n}
create_box 1 box
create_atoms 1 box
mass 1 1.061
asph_shape all {G} 0 0 0 rho 1.061 u 1.0
pair_style asph shear 100
pair_coeff 1 1 {cut}
fix int all asph
run 0
"""


def expected_counts(n, g, cut):
    p = np.array([(i, j, k) for i in range(n + 1) for j in range(n + 1) for k in range(n + 1)],
                 dtype=float)
    r = p[:, None, :] - p[None, :, :]
    d = np.linalg.norm(r, axis=2)
    within = (d < cut) & (d > 0)
    inside = within & (np.linalg.norm(r * np.array(g), axis=2) <= ETA_CUT)
    return within.sum() / len(p), inside.sum() / len(p)


# Catches: a missing or wrong report (semi-axis not eta_cut/lambda_min, neighbour
# counts not summed over ranks or counted twice with newton off), and a cutoff
# shorter than the kernel ellipsoid passing without a warning.
@pytest.mark.parametrize("np_,newton", [(1, "on"), (2, "on"), (2, "off")])
def test_setup_report_and_truncation_warning(np_, newton):
    cut = 6.0
    p = run_lmp(script(cut).replace("boundary", f"newton {newton}\nboundary"), np=np_)
    assert p.returncode == 0, p.out[-2000:]
    m = re.search(r"pair_style asph: largest kernel semi-axis eta_cut/lambda_min\(G\) = (\S+) "
                  r"\(eta_cut = (\S+)\); mean neighbours per atom: (\S+) within the pair cutoff, "
                  r"(\S+) inside a kernel ellipsoid", p.out)
    assert m, p.out[-2000:]
    semi, eta, n_cut, n_kernel = map(float, m.groups())
    assert np.isclose(eta, ETA_CUT, rtol=1e-4)
    assert np.isclose(semi, ETA_CUT / 0.4, rtol=1e-4)
    ref_cut, ref_kernel = expected_counts(5, (0.8, 0.8, 0.4), cut)
    assert abs(n_cut - ref_cut) < 0.06 and abs(n_kernel - ref_kernel) < 0.06, \
        (n_cut, ref_cut, n_kernel, ref_kernel)
    assert n_kernel < n_cut          # the cutoff (6) reaches beyond the ellipsoid in x, y
    assert re.search(r"WARNING: pair_style asph: pair_coeff 1 1 cutoff 6 is smaller than the "
                     r"largest kernel semi-axis 8\.57\d*: the kernel ellipsoid is truncated", p.out)


def test_no_warning_when_cutoff_covers_kernel():
    p = run_lmp(script(9.0))
    assert p.returncode == 0, p.out[-2000:]
    assert "kernel ellipsoid is truncated" not in p.out


def trajectory(pair, steps=5):
    lmp = new_lammps()
    lmp.commands_string(f"""{free_block(4, 1.061)}asph_shape all 0.8 0.8 0.8 0 0 0 rho 2.648 u 1.0
velocity all create 1e9 4928 loop geom
pair_style asph {pair}
pair_coeff 1 1 4.5
fix int all asph
timestep 1e-6
run {steps}
""")
    out = np.concatenate([np.array(lmp.gather_atoms(f, 1, c)) for f, c in
                          [("x", 3), ("v", 3), ("rho", 1), ("esph", 1), ("smd_stress", 6),
                           ("smd_data_9", 9)]])
    lmp.close()
    return out


# Catches: a material file that is read wrongly (a value into the wrong parameter,
# one left at its default) and keywords that do not override the file.
def test_material_file_equals_keywords():
    paper = "alpha_W 0.1 h_cr 1.4 alpha_Pi 2 beta_Pi 5 eps 0.01 shear 4.691e7"
    a = trajectory(f"file {POT}")
    b = trajectory(paper)
    assert np.array_equal(a, b)
    c = trajectory(f"file {POT} eps 0.5 shear 1e7")
    d = trajectory("alpha_W 0.1 h_cr 1.4 alpha_Pi 2 beta_Pi 5 eps 0.5 shear 1e7")
    assert np.array_equal(c, d)
    assert not np.array_equal(a, c)
