"""The tribology styles together on a small slider-on-substrate system (the paper's
set-up in miniature, units micro, the paper's K, K_a, r_cut and lattice spacing):
compute tribo/friction equals the sum of its parts and the fixes' per-atom forces;
a static loaded contact carries exactly the applied load; a restart in the middle
of sliding continues exactly; 1, 2 and 4 MPI ranks give the same contact forces."""

import os

import numpy as np
import pytest
from lammps import LMP_STYLE_ATOM, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, LMP_TYPE_SCALAR, \
    LMP_TYPE_VECTOR

from asph_testutil import new_lammps, run_lmp

A = 0.7374         # lattice spacing = |l_a| (doc/model.md section 9)
K = 104.0          # PT spring, nN/um
KC = 20.8          # K_x = K_y = K_z = 0.2 K
RCUT = 1.0428      # sqrt(2) |l_a|


def system(V=0.0, load=0.0, gamma=20.0, substrate="fixed", newton="on", procs="", gap=1):
    """Substrate 6 x 6 x 2 (type 1), slider 3 x 3 x 2 (type 2) `gap` spacings above it,
    periodic in x, y. LJ inside each body (no cross term: the bodies interact only
    through fix tribo/contact). The slider is on springs (fix tribo/spring) and damped
    towards (V, 0, 0); the substrate is held (`fixed`) or free but for its bottom
    layer and damped towards 0 (`free`). Groups: slbot and subtop are the two contact
    layers. compute fri = eq. 20-22 over the contact layer, friall over the slider."""
    sub_int = "" if substrate == "fixed" else \
        "fix isub subfree nve\nfix dsub subfree tribo/damp 100 0 0 0\n"
    return f"""units micro
atom_style asph
atom_modify map array
newton {newton}
boundary p p f
{procs}
lattice sc {A}
region box block 0 6 0 6 -0.5 {2.5 + gap}
create_box 2 box
region rsub block 0 6 0 6 -0.1 1.1
region rsl block 2 4.9 2 4.9 {0.9 + gap} {2.1 + gap}
create_atoms 1 region rsub
create_atoms 2 region rsl
mass * 1.061
region top block INF INF INF INF 0.9 1.1
region bot block INF INF INF INF {0.9 + gap} {1.1 + gap}
region base block INF INF INF INF -0.1 0.1
group sub type 1
group slider type 2
group top region top
group bot region bot
group base region base
group subtop intersect sub top
group slbot intersect slider bot
group subfree subtract sub base
pair_style lj/cut 1.2
pair_modify shift yes
pair_coeff * * 0.0 0.657
pair_coeff 1 1 2.0 0.657
pair_coeff 2 2 2.0 0.657
neigh_modify delay 0 every 1 check yes
timestep 1e-3
fix int slider nve
fix spr slider tribo/spring {K} {V} load {load}
fix dmp slider tribo/damp {gamma} {V} 0 0
{sub_int}fix con slbot tribo/contact subtop {KC} {KC} {KC} {RCUT}
compute fri slbot tribo/friction spr con
compute friall slider tribo/friction spr con
thermo_style custom step c_fri[1] c_fri[2] c_fri[3] c_friall[2] f_con[4]
thermo 100
"""


def by_id(lmp, arr):
    ids = np.array(lmp.numpy.extract_atom("id"))
    return np.array(arr, copy=True)[np.argsort(ids)]


def fri(lmp, cid):
    return np.array(lmp.numpy.extract_compute(cid, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR))


def peratom(lmp, fid):
    return by_id(lmp, lmp.numpy.extract_fix(fid, LMP_STYLE_ATOM, LMP_TYPE_ARRAY))


def test_friction_is_sum_of_parts():
    """During sliding (V = 50 m/s, load 200 nN): F_fri = F_fri spring + F_fri contact,
    F_nor = F_nor spring + F_nor contact, mu = F_fri / F_nor, and the parts are the
    x and z sums of the fixes' per-atom forces over the compute's group.
    Catches: a part taken from the wrong component (y for z) or from the wrong fix,
    the group ignored (all atoms summed), mu inverted, a part left out of the total."""
    lmp = new_lammps()
    lmp.commands_string(system(V=50.0, load=200.0, substrate="free") + "run 60")
    types = by_id(lmp, lmp.numpy.extract_atom("type"))
    mask_bot = by_id(lmp, lmp.numpy.extract_atom("x"))[:, 2] < 2.5 * A
    fs, fc = peratom(lmp, "spr"), peratom(lmp, "con")
    for cid, sel in (("fri", (types == 2) & mask_bot), ("friall", types == 2)):
        v = fri(lmp, cid)
        parts = [fs[sel, 0].sum(), fc[sel, 0].sum(), fs[sel, 2].sum(), fc[sel, 2].sum()]
        np.testing.assert_allclose(v[3:], parts, rtol=1e-12, atol=1e-9)
        assert v[0] == pytest.approx(v[3] + v[4], rel=1e-14)
        assert v[1] == pytest.approx(v[5] + v[6], rel=1e-14)
        assert v[2] == pytest.approx(v[0] / v[1], rel=1e-14)
        assert v[1] > 0 and v[4] != 0.0 and v[3] != 0.0    # pressed down, sliding
    lmp.close()


def test_mu_zero_without_normal_force():
    """Slider at its reference positions, no load, no contact (two spacings above the
    substrate, beyond r_cut): F_nor = 0 gives mu = 0, not NaN or inf."""
    lmp = new_lammps()
    lmp.commands_string(system(gap=2) + "run 0")
    assert lmp.extract_fix("con", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 3) == 0
    v = fri(lmp, "friall")
    assert v[1] == 0.0 and v[2] == 0.0
    lmp.close()


def test_static_loaded_contact_carries_the_load():
    """Slider pressed with load 200 nN onto the held substrate, damped to rest:
    measured F_nor over the slider = the load to 1e-9 (relative), F_fri = 0 (V = 0).
    Over the contact layer alone (the paper's N_f), F_nor is lower by exactly the
    spring z-forces of the layers above it. Catches: a load not spread over the
    group (or with the wrong sign), contact forces missing from F_nor, F_nor of
    the opposite sign convention."""
    load = 200.0
    lmp = new_lammps()
    lmp.commands_string(system(load=load) + "run 6000")
    v, vb = fri(lmp, "friall"), fri(lmp, "fri")
    vel = np.abs(np.array(lmp.numpy.extract_atom("v"))).max()
    assert vel < 1e-8
    assert v[1] == pytest.approx(load, rel=1e-9)
    assert abs(v[0]) < 1e-9 * load
    assert v[6] > 0.25 * load    # a good part of the load goes through the contacts
    fs = peratom(lmp, "spr")
    upper = (by_id(lmp, lmp.numpy.extract_atom("type")) == 2) & \
        (by_id(lmp, lmp.numpy.extract_atom("x"))[:, 2] > 2.5 * A)
    assert vb[1] == pytest.approx(load - fs[upper, 2].sum(), rel=1e-9)
    print(f"static contact: load {load}, F_nor {v[1]:.12g} (slider), {vb[1]:.12g} "
          f"(contact layer), F_fri {v[0]:.3g}, max |v| {vel:.2g}")
    lmp.close()


def unwrapped(lmp):
    x = np.array(lmp.numpy.extract_atom("x"))
    img = np.array(lmp.numpy.extract_atom("image")).astype(np.int64)
    flags = np.column_stack([(img & 1023) - 512, ((img >> 10) & 1023) - 512, (img >> 20) - 512])
    box = np.array(lmp.extract_box()[1]) - np.array(lmp.extract_box()[0])
    return by_id(lmp, x + flags * box)


def snapshot(lmp):
    out = {name: by_id(lmp, lmp.numpy.extract_atom(name)) for name in ("v", "f")}
    out["xu"] = unwrapped(lmp)
    out["spr"], out["con"] = peratom(lmp, "spr"), peratom(lmp, "con")
    out["fri"] = fri(lmp, "fri")
    out["t"] = lmp.extract_fix("spr", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 3)
    out["edmp"] = lmp.extract_fix("dmp", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR)
    return out


def test_restart_in_the_middle_continues_exactly(tmp_path):
    """Sliding at 50 m/s with load, free damped substrate: 300 steps, write_restart,
    read_restart in a fresh instance, re-specify the fixes, 300 more steps; equals
    the uninterrupted 600 steps (positions, velocities, forces, per-atom spring and
    contact forces, friction vector, sliding time, damping energy).
    Catches: sliding time not restored (anchors jump back by V t), damping energy
    reset, x0 not in the restart file."""
    script = system(V=50.0, load=200.0, substrate="free")
    ref = new_lammps()
    ref.commands_string(script + "run 600")
    want = snapshot(ref)
    ref.close()

    first = new_lammps()
    restart = os.path.join(tmp_path, "half.restart")
    first.commands_string(script + f"run 300\nwrite_restart {restart}")
    first.close()

    fixes = script[script.index("neigh_modify"):]    # what restart files do not keep
    second = new_lammps()
    second.commands_string(f"read_restart {restart}\n" + fixes + "run 300")
    got = snapshot(second)
    second.close()

    assert got["t"] == pytest.approx(0.6, rel=1e-12)
    for key in want:
        np.testing.assert_allclose(got[key], want[key], rtol=1e-10, atol=1e-10, err_msg=key)
    print("restart: max |dx| = %.3g, max |df| = %.3g" %
          (np.abs(got["xu"] - want["xu"]).max(), np.abs(got["f"] - want["f"]).max()))


def contact_forces(np_, newton, steps):
    """Contact forces (per atom, in the order of their initial lattice positions: atom
    IDs depend on the decomposition) and c_fri after `steps` steps, from lmp_asph on
    np_ ranks, the domain cut at the contact plane (z = 1.5 spacings)."""
    procs = {1: "", 2: "processors 1 1 2", 4: "processors 2 1 2"}[np_]
    script = system(V=50.0, load=200.0, substrate="free", newton=newton, procs=procs) + \
        f"""write_dump all custom init.dump id x y z modify sort id format float %.17g
run {steps}
write_dump all custom forces.dump id f_con[1] f_con[2] f_con[3] modify sort id format float %.17g
variable a equal c_fri[1]
variable b equal c_fri[2]
print "FRI $(v_a:%.17g) $(v_b:%.17g)"
"""
    p = run_lmp(script, np=np_)
    assert p.returncode == 0, p.out[-3000:]
    init = np.loadtxt(os.path.join(p.cwd, "init.dump"), skiprows=9)
    data = np.loadtxt(os.path.join(p.cwd, "forces.dump"), skiprows=9)
    lattice = np.round(init[:, 1:] / A).astype(int)
    order = np.lexsort(lattice.T)
    line = [l for l in p.out.splitlines() if l.startswith("FRI ")][-1]
    return data[order, 1:], np.array(line.split()[1:], dtype=float)


@pytest.mark.parametrize("newton", ["on", "off"])
def test_mpi_ranks_same_contact_forces(newton):
    """1, 2 and 4 ranks, newton_pair on and off: the same per-atom contact forces
    and friction sums at step 0 (1e-13) and after 200 steps of sliding (1e-9),
    with every contact pair cut by a rank boundary.
    Catches: ghost pairs counted twice or not at all, forces on ghosts lost."""
    ref0, fri0 = contact_forces(1, newton, 0)
    ref, fri_ref = contact_forces(1, newton, 200)
    assert np.abs(ref0).max() > 1.0 and np.abs(ref).max() > 1.0
    for np_ in (2, 4):
        got0, f0 = contact_forces(np_, newton, 0)
        got, f = contact_forces(np_, newton, 200)
        np.testing.assert_allclose(got0, ref0, rtol=1e-13, atol=1e-12)
        np.testing.assert_allclose(f0, fri0, rtol=1e-13)
        np.testing.assert_allclose(got, ref, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(f, fri_ref, rtol=1e-9)
