"""pair_style asph + fix asph give the same trajectory on 1, 2 and 4 MPI ranks,
with newton on and off, under pair_style hybrid/overlay, and across
write_restart/read_restart.

The system is a small block with everything switched on: anisotropic, rotated,
per-atom different G; random S, rho, u and velocities; shear modulus and
artificial viscosity. Compared after a short run: x, v, rho, u, G, S.
Positions, velocities, rho, u come from a data file; G and S (which data files
of atom_style asph do not carry) are set by atom ID through the Python module."""

import json
import os

import numpy as np
import pytest

from asph_testutil import TEST_PRECISION, run_python

RTOL = 1e-10
FIELDS = [("x", 1, 3), ("v", 1, 3), ("rho", 1, 1), ("esph", 1, 1), ("smd_data_9", 1, 9),
          ("smd_stress", 1, 6)]


def rotation(a, b, c):
    ca, sa, cb, sb, cc, sc = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(c), np.sin(c)
    rz = np.array([[ca, -sa, 0], [sa, ca, 0], [0, 0, 1]])
    ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    rx = np.array([[1, 0, 0], [0, cc, -sc], [0, sc, cc]])
    return rz @ ry @ rx


def write_block(d, n=(8, 7, 6), seed=7, types=None, gap=0.0):
    """Simple-cubic block (spacing 1 um): block.data (id type rho u x x0, velocities)
    and gs.npy (per atom ID: G row-major, S Voigt). types(pts) -> per-atom type;
    gap: extra z shift of the type-2 atoms."""
    rng = np.random.default_rng(seed)
    pts = np.array([(i, j, k) for k in range(n[2]) for j in range(n[1]) for i in range(n[0])],
                   dtype=float)
    N = len(pts)
    types = np.ones(N, dtype=int) if types is None else types(pts)
    pts[types == 2, 2] += gap
    lo, hi = pts.min(0) - 1, pts.max(0) + 1
    lines = ["ASPH-TRIBO test block", "", f"{N} atoms", f"{types.max()} atom types", ""]
    lines += [f"{lo[d]} {hi[d]} {a}lo {a}hi" for d, a in enumerate("xyz")]
    lines += ["", "Masses", ""] + [f"{t} 1.061" for t in range(1, types.max() + 1)]
    lines += ["", "Atoms # asph", ""]
    gs = np.zeros((N, 15))
    for i in range(N):
        Q = rotation(*rng.uniform(-0.5, 0.5, 3))
        gs[i, :9] = (Q.T @ np.diag(rng.uniform(0.75, 0.9, 3)) @ Q).ravel()
        S = rng.normal(0.0, 5.0, 6)
        S[:3] -= S[:3].mean()
        gs[i, 9:] = S
        rho = 1.061 * (1 + 0.02 * rng.uniform(-1, 1))
        u = 10.0 * (1 + 0.1 * rng.uniform(-1, 1))
        vals = [rho, u, *pts[i], *pts[i]]
        lines.append(f"{i + 1} {types[i]} " + " ".join(repr(float(v)) for v in vals))
    vel = rng.normal(0.0, 0.5, (N, 3))
    lines += ["", "Velocities", ""]
    lines += [f"{i + 1} " + " ".join(repr(float(v)) for v in vel[i]) for i in range(N)]
    with open(os.path.join(d, "block.data"), "w") as f:
        f.write("\n".join(lines) + "\n")
    np.save(os.path.join(d, "gs.npy"), gs)


DRIVER = r'''
import json, numpy as np, asphtribo
lmp = asphtribo.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
me = lmp.extract_setting("world_rank")

def set_GS():
    gs = np.load("gs.npy")
    n = lmp.extract_global("nlocal")
    tag = lmp.numpy.extract_atom("id", nelem=n)
    lmp.numpy.extract_atom("smd_data_9", nelem=n)[:] = gs[tag - 1, :9]
    lmp.numpy.extract_atom("smd_stress", nelem=n)[:] = gs[tag - 1, 9:]

def save(name):
    out = {f: list(lmp.gather_atoms(f, t, c)) for f, t, c in FIELDS}
    out["type"] = list(lmp.gather_atoms("type", 0, 1))
    # pressure times volume: the shrink-wrapped box depends on when atoms were
    # last re-neighboured, the virial does not
    if lmp.extract_global("ntimestep") > 0:
        out["pv"] = lmp.get_thermo("press") * lmp.get_thermo("vol")
    if me == 0:
        json.dump(out, open(name, "w"))

FIELDS = %(fields)r
%(body)s
'''


def script_head(newton="on",
                pair=f"pair_style asph shear 100 precision {TEST_PRECISION}\npair_coeff 1 1 5.0"):
    return f"""units micro
atom_style asph
atom_modify map array
boundary s s s
newton {newton}
comm_modify vel yes
read_data block.data
{pair}
fix int all asph
timestep 0.01
"""


def drive(d, body, np_=1):
    p = run_python(DRIVER % {"fields": FIELDS, "body": body}, np=np_, cwd=d)
    assert p.returncode == 0, p.out[-3000:]
    return p


def load(d, name):
    raw = json.load(open(os.path.join(d, name)))
    return {f: np.array(raw[f]).reshape(-1, c) for f, t, c in FIELDS} | \
        {"type": np.array(raw["type"]), "pv": raw.get("pv")}


def assert_same(a, b, rtol=RTOL, what=""):
    for f, _, _ in FIELDS:
        err = np.abs(a[f] - b[f]).max() / np.abs(a[f]).max()
        assert err < rtol, f"{what}: {f} differs by {err:.3g} (relative)"
    # the virial: f.r with newton on, pair by pair (ev_tally_xyz) with newton off
    assert abs(a["pv"] - b["pv"]) < rtol * abs(a["pv"]), (what, a["pv"], b["pv"])


def standard_run(newton="on", pair=None, steps=20):
    head = script_head(newton) if pair is None else script_head(newton, pair)
    return f"lmp.commands_string({head!r})\nset_GS()\nlmp.command('run {steps}')\nsave('out.json')"


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    d = str(tmp_path_factory.mktemp("parallel"))
    write_block(d)
    return d


@pytest.fixture(scope="module")
def reference(workdir):
    drive(workdir, standard_run().replace("out.json", "ref.json"))
    return load(workdir, "ref.json")


# Catches: a missing or double ghost contribution (reverse communication of L, the
# j side of a pair with newton on/off, the virial tally), ghosts with stale
# rho/u/G/S/vest (vest of the ghosts at setup), and the fix's per-atom storage lost
# when atoms migrate.
@pytest.mark.parametrize("np_,newton", [(1, "off"), (2, "on"), (2, "off"), (4, "on"),
                                        (4, "off")])
def test_ranks_and_newton(workdir, reference, np_, newton):
    name = f"np{np_}_{newton}.json"
    drive(workdir, standard_run(newton).replace("out.json", name), np_)
    state = load(workdir, name)
    assert_same(reference, state, what=f"np {np_} newton {newton}")


# Catches: hybrid/overlay changing the asph result (skip lists, instance numbering).
def test_hybrid_overlay_same(workdir, reference):
    pair = "pair_style hybrid/overlay asph shear 100 zero 5.0\npair_coeff 1 1 asph 5.0\n" \
           "pair_coeff 1 1 zero"
    drive(workdir, standard_run(pair=pair).replace("out.json", "hybrid.json"), 2)
    assert_same(reference, load(workdir, "hybrid.json"), what="hybrid/overlay")


# Catches: state that the restart file does not carry (pair settings, fix storage
# needed across steps) or a restart that changes the rates at the run start.
def test_restart_continues(workdir):
    a = f"""lmp.commands_string({script_head()!r})
set_GS()
lmp.command("run 10")
lmp.command("write_restart r.bin")
lmp.command("run 10")
save("restart_a.json")"""
    drive(workdir, a)
    b = """lmp.commands_string('''units micro
atom_style asph
read_restart r.bin
fix int all asph''')
lmp.command("run 10")
save("%s")"""
    p = drive(workdir, b % "restart_b.json")
    drive(workdir, b % "restart_c.json", 2)
    ref = load(workdir, "restart_a.json")
    assert_same(ref, load(workdir, "restart_b.json"), rtol=1e-13, what="restart")
    assert_same(ref, load(workdir, "restart_c.json"), what="restart on 2 ranks")


# Catches: ASPH coupling between bodies whose cross pair is given to another style.
# Two blocks (types 1, 2) within kernel range of each other; with the cross pair on
# `zero`, each block's momentum is conserved on its own (and it is not when the
# cross pair is ASPH, checked too so that the test can fail).
def test_hybrid_two_bodies(tmp_path):
    d = str(tmp_path)
    write_block(d, n=(6, 6, 6), types=lambda p: np.where(p[:, 2] >= 3, 2, 1), gap=0.5)

    def momenta(pair, name):
        body = f"""lmp.commands_string({script_head(pair=pair)!r})
set_GS()
save("{name}0.json")
lmp.command("run 30")
save("{name}1.json")"""
        drive(d, body)
        out = []
        for k in (0, 1):
            s = load(d, f"{name}{k}.json")
            out.append([1.061 * s["v"][s["type"] == t].sum(0) for t in (1, 2)])
        return [np.abs(out[1][t] - out[0][t]).max() for t in (0, 1)]

    apart = momenta("pair_style hybrid/overlay asph shear 100 zero 5.0\n"
                    "pair_coeff 1 1 asph 5.0\npair_coeff 2 2 asph 5.0\npair_coeff 1 2 zero",
                    "apart")
    assert max(apart) < 1e-10, f"momentum exchanged between the bodies: {apart}"
    coupled = momenta(f"pair_style asph shear 100 precision {TEST_PRECISION}\n"
                      "pair_coeff * * 5.0", "coupled")
    assert min(coupled) > 1e-3, f"coupled bodies exchange no momentum: {coupled}"
