"""Box and atom changes that a LAMMPS user makes around the package's styles, each
supported (the same answer as a set-up that did not make the change) or stopped with
an error that names the command:

- a triclinic periodic box, atoms across the tilted boundaries: the same forces and
  trajectory as the same periodic solid in an orthogonal box (4 copies of the cell);
- `comm_style tiled` with `balance ... rcb`, and `fix balance` (shift and rcb): the
  same state and thermo as the brick decomposition, to round-off;
- `change_box` (a scaled box, remapped) and `delete_atoms` between runs, and
  `write_data` / `read_data` between runs: the run after the change equals a run
  set up from scratch with the changed state (both are run starts);
- `run N every M`: equal to M-step runs one after the other, and with `pre no post
  no` to one run of N steps;
- `rerun` of a dump: the forces of the run that wrote it;
- a group with no atoms, for every fix and compute of the package.

The systems are small periodic blocks with everything non-trivial (random anisotropic
G, S, rho, u, velocities, jittered positions), set through the Python module; compared
are x, v, rho, u, G, S by atom ID (positions as displacements) and the forces."""

import json
import os
import re

import numpy as np
import pytest

from asph_testutil import LAMMPS_VERSION, expect_error, run_lmp, run_python

RTOL = 1e-10
# fields by their lammps names, per-atom count
FIELDS = [("v", 3), ("rho", 1), ("esph", 1), ("smd_data_9", 9), ("smd_stress", 6)]

DRIVER = r'''
import json, sys, numpy as np, asphtribo
lmp = asphtribo.lammps(cmdargs=["-log", "none", "-nocite"])
me = lmp.extract_setting("world_rank")
FIELDS = %(fields)r

def set_state(name):
    """G, S (and v, rho, u) of the local atoms by atom ID from the saved state"""
    st = json.load(open(name))
    n = lmp.extract_global("nlocal")
    tag = lmp.numpy.extract_atom("id", nelem=n)
    idx = {int(t): k for k, t in enumerate(st["id"])}
    rows = [idx[int(t)] for t in tag]
    for f, c in FIELDS:
        a = np.array(st[f]).reshape(-1, c)[rows]
        lmp.numpy.extract_atom(f, nelem=n)[:] = a if c > 1 else a[:, 0]

def save(name, thermo=False):
    """every field of every atom (gather_atoms_concat: atom IDs need not be 1..N)"""
    out = {"id": [int(t) for t in lmp.gather_atoms_concat("id", 0, 1)]}
    for f, c in FIELDS + [("x", 3), ("f", 3)] + [("image", 1)]:
        out[f] = list(lmp.gather_atoms_concat(f, 0 if f == "image" else 1, c))
    lo, hi, xy, yz, xz = lmp.extract_box()[:5]
    out["box"] = [list(lo), list(hi), xy, yz, xz]
    out["step"] = lmp.extract_global("ntimestep")
    # (only right after a run: thermo keywords are current then)
    out["thermo"] = [lmp.get_thermo(k) for k in ("ke", "press")] if thermo else None
    if me == 0:
        json.dump(out, open(name, "w"))

%(body)s
'''


def drive(d, body, np_=1):
    p = run_python(DRIVER % {"fields": FIELDS, "body": body}, np=np_, cwd=d, timeout=300)
    assert p.returncode == 0, p.out[-3000:]
    return p


def load(d, name):
    """the saved state, sorted by atom ID"""
    raw = json.load(open(os.path.join(d, name)))
    ids = np.array(raw["id"])
    order = ids.argsort()
    out = {"id": ids[order], "box": raw["box"], "step": raw["step"], "thermo": raw["thermo"]}
    for f, c in FIELDS + [("x", 3), ("f", 3), ("image", 1)]:
        a = np.array(raw[f]).reshape(-1, c)[order]
        out[f] = a
    return out


def rel(a, b):
    return float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300))


def assert_same(a, b, rtol=RTOL, what=""):
    """every field and the forces, by atom ID; returns the largest relative differences"""
    assert np.array_equal(a["id"], b["id"]), what
    worst = {}
    for f, _ in FIELDS + [("f", 3)]:
        worst[f] = rel(a[f], b[f])
        assert worst[f] < rtol, f"{what}: {f} differs by {worst[f]:.3g} (relative)"
    return worst


def write_data(path, pos, box, vel):
    """an asph data file of one atom type: positions (N, 3), box (lo, hi, xy, xz, yz),
    velocities; rho and u are set afterwards (set_state)"""
    lo, hi, xy, xz, yz = box
    N = len(pos)
    lines = ["ASPH-TRIBO box-change test", "", f"{N} atoms", "1 atom types", ""]
    lines += [f"{lo[k]!r} {hi[k]!r} {a}lo {a}hi" for k, a in enumerate("xyz")]
    if xy or xz or yz:
        lines.append(f"{xy!r} {xz!r} {yz!r} xy xz yz")
    lines += ["", "Masses", "", "1 1.061", "", "Atoms # asph", ""]
    for i in range(N):
        lines.append(f"{i + 1} 1 1.061 1.0 " + " ".join(repr(float(v)) for v in pos[i])
                     + " " + " ".join(repr(float(v)) for v in pos[i]))
    lines += ["", "Velocities", ""]
    lines += [f"{i + 1} " + " ".join(repr(float(v)) for v in vel[i]) for i in range(N)]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def random_state(N, seed, g=(1.2, 1.5)):
    """per-atom G (rotated, anisotropic, eigenvalues in g), deviatoric S, rho, u, v as a
    saved-state dict for set_state (atom IDs 1..N)"""
    rng = np.random.default_rng(seed)
    G, S = np.zeros((N, 9)), np.zeros((N, 6))
    for i in range(N):
        q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        G[i] = (q @ np.diag(rng.uniform(*g, 3)) @ q.T).ravel()
        s = rng.normal(0.0, 5.0, 6)
        s[:3] -= s[:3].mean()
        S[i] = s
    return {"id": list(range(1, N + 1)), "v": rng.normal(0.0, 0.3, (N, 3)).ravel().tolist(),
            "rho": (1.061 * (1 + 0.02 * rng.uniform(-1, 1, N))).tolist(),
            "esph": (10.0 * (1 + 0.1 * rng.uniform(-1, 1, N))).tolist(),
            "smd_data_9": G.ravel().tolist(), "smd_stress": S.ravel().tolist()}


def head(data, extra="", cut=3.0, boundary="p p p"):
    return f"""units micro
atom_style asph
atom_modify map array
boundary {boundary}
comm_modify vel yes
{extra}
read_data {data}
pair_style asph shear 100
pair_coeff * * {cut}
fix int all asph
timestep 0.005
thermo_modify format float %.17g
"""


def block(d, n=(6, 6, 6), seed=3, name="block", jitter=0.05, zgap=0):
    """a jittered simple-cubic periodic block (spacing 1) of n sites with zgap empty
    layers above it (a gap wider than the cutoff: the z images do not touch):
    block.data and block.json (its state)"""
    rng = np.random.default_rng(seed)
    pts = np.array([(i, j, k) for k in range(n[2]) for j in range(n[1]) for i in range(n[0])],
                   dtype=float) + 0.5 + rng.uniform(-jitter, jitter, (n[0] * n[1] * n[2], 3))
    st = random_state(len(pts), seed)
    box = ([0.0, 0.0, 0.0], [float(n[0]), float(n[1]), float(n[2] + zgap)], 0.0, 0.0, 0.0)
    write_data(os.path.join(d, name + ".data"), pts, box, np.array(st["v"]).reshape(-1, 3))
    json.dump(st, open(os.path.join(d, name + ".json"), "w"))
    return pts, st


def standard(d, name, cmds, np_=1, data="block", extra="", boundary="p p p"):
    """set up from data + state, `cmds` (Python lines), save the state as `name`"""
    return standard_many(d, {name: cmds}, np_, data, extra, boundary)[name]


def standard_many(d, runs, np_=1, data="block", extra="", boundary="p p p"):
    """standard() for each {name: cmds} of `runs`, one after the other in one process
    (`clear` between them: each starts from the same fresh set-up)"""
    body = ""
    for name, cmds in runs.items():
        body += "lmp.command('clear')\n" if body else ""
        body += (f"lmp.commands_string({head(data + '.data', extra, boundary=boundary)!r})\n"
                 f"set_state({data + '.json'!r})\n" + cmds + f"\nsave({name!r})\n")
    drive(d, body, np_)
    return {name: load(d, name) for name in runs}


# ------------------------------------------------------------------ triclinic box

# Catches: ghost atoms of a tilted periodic box put at the wrong image (the pair's own
# cluster binning or image shifts assuming an orthogonal box), G, S or vest of ghosts
# across the tilted boundary not sent, a cutoff that misses atoms through the tilted
# faces.
@pytest.mark.parametrize("np_", [1, 2])
def test_triclinic_box_same_as_orthogonal_copies(tmp_path, np_):
    """A triclinic periodic cell, a = (6,0,0), b = (3,6,0), c = (1.5,3,6) (tilts xy = 3
    = Lx/2, xz = 1.5, yz = 3 = Ly/2), of 216 jittered atoms; the same periodic solid
    in the orthogonal box 6 x 12 x 12 is 4 copies of the cell (shifted by 0, b, c, b+c:
    the cosets of the orthogonal box's lattice in the cell's). Every copy of an atom
    must get the force, drho, du and the trajectory of the atom in the tilted box."""
    d = str(tmp_path)
    rng = np.random.default_rng(11)
    L = 6.0
    a, b, c = np.array([L, 0, 0]), np.array([L / 2, L, 0]), np.array([L / 4, L / 2, L])
    frac = np.array([(i, j, k) for k in range(6) for j in range(6) for i in range(6)],
                    dtype=float) + 0.5 + rng.uniform(-0.05, 0.05, (216, 3))
    pos = frac[:, :1] / 6 * a + frac[:, 1:2] / 6 * b + frac[:, 2:] / 6 * c
    st = random_state(216, 5)
    vel = np.array(st["v"]).reshape(-1, 3)
    write_data(os.path.join(d, "tri.data"), pos, ([0.0] * 3, [L] * 3, L / 2, L / 4, L / 2), vel)
    json.dump(st, open(os.path.join(d, "tri.json"), "w"))
    shifts = [np.zeros(3), b, c, b + c]
    big = np.array([L, 2 * L, 2 * L])
    opos = np.concatenate([np.mod(pos + s, big) for s in shifts])
    ost = {k: (v * 4 if k != "id" else list(range(1, 865))) for k, v in st.items()}
    write_data(os.path.join(d, "ortho.data"), opos, ([0.0] * 3, big.tolist(), 0, 0, 0),
               np.tile(vel, (4, 1)))
    json.dump(ost, open(os.path.join(d, "ortho.json"), "w"))
    for name in ("tri", "ortho"):
        drive(d, f"lmp.commands_string({head(name + '.data')!r})\n"
                 f"set_state({name + '.json'!r})\nlmp.command('run 0')\nsave('{name}0.json')\n"
                 f"lmp.command('run 10')\nsave('{name}.json')\n", np_)
    for when in ("0", ""):
        t, o = load(d, f"tri{when}.json"), load(d, f"ortho{when}.json")
        assert abs(t["box"][2] - L / 2) < 1e-12 and t["box"][4] == L / 4
        assert np.abs(t["f"]).max() > 1.0 and np.abs(t["v"] - vel).max() > (-1 if when else 0)
        for k in range(4):
            part = {f: o[f][216 * k:216 * (k + 1)] for f in o if f not in ("box", "step", "thermo")}
            part["id"] = t["id"]
            worst = assert_same(part, t, rtol=1e-9, what=f"copy {k} after run {when or 10}")
        print(f"triclinic vs orthogonal copies, {np_} rank(s), step {t['step']}: {worst}")


# ------------------------------------------------------------------ balance, comm tiled

BALANCE = {
    "brick": "",
    "balance shift z": "balance 1.0 shift z 10 1.0",
    "tiled + balance rcb": "comm_style tiled\nbalance 1.0 rcb",
    "fix balance shift": "fix bal all balance 5 1.0 shift z 10 1.0",
    "tiled + fix balance rcb": "comm_style tiled\nfix bal all balance 5 1.0 rcb",
}


# Catches: a pair or fix that loses or doubles ghost contributions when the domain is
# cut unevenly or by recursive bisection (comm tiled's ghost exchange, its reverse
# communication of L), per-atom fix storage lost when fix balance migrates atoms in a
# run, and a claim (examples/common/README.md) that fix balance changes results at
# round-off only.
def test_balance_and_comm_tiled_same_as_brick(tmp_path):
    """A 6 x 6 x 6 block in the lower half of a periodic box 6 x 6 x 12, on 2 ranks
    (split in z at 6: at the start rank 1 has no atoms): each way of balancing gives
    the brick decomposition's state and thermo after 20 steps, to round-off, and fix
    balance did move the cut (its imbalance factor ends near 1, from 2)."""
    d = str(tmp_path)
    block(d, zgap=6)
    # (re-neighbouring every step: fix balance balances then, and atoms move between the
    # ranks in the middle of a step, with fix asph's rates of the step's first half)
    # and the block drifts up by 0.5 um in the run, so that its atoms cross the cuts
    thermo = ("thermo_style custom step ke press pxy c_r[1] c_r[2]\n"
              "thermo_modify format float %.17g\nneigh_modify every 1 delay 0 check no\n"
              "velocity all set NULL NULL 5.0 sum yes")
    body = ""
    for name, cmd in BALANCE.items():
        body += f"""lmp.command("clear")
lmp.commands_string({head('block.data', 'processors 1 1 2')!r})
set_state('block.json')
lmp.commands_string('''compute rr all property/atom rho esph
compute r all reduce sum c_rr[1] c_rr[2]
{thermo}
{cmd}''')
lmp.command("run 20")
imb = lmp.extract_fix("bal", 0, 0) if {"fix" in cmd} else None
if me == 0:
    json.dump({{"imb": imb, "r": [lmp.get_thermo("c_r[1]"), lmp.get_thermo("c_r[2]")]}},
              open("{name}.imb", "w"))
save({name + '.json'!r}, thermo=True)
"""
    drive(d, body, 2)
    runs = {name: load(d, name + ".json") | json.load(open(os.path.join(d, name + ".imb")))
            for name in BALANCE}
    ref = runs["brick"]
    assert np.abs(ref["f"]).max() > 1.0
    for name, r in runs.items():
        if name == "brick":
            continue
        worst = assert_same(r, ref, what=name)
        for k in range(2):
            assert abs(r["thermo"][k] - ref["thermo"][k]) <= RTOL * abs(ref["thermo"][k]), \
                (name, k, r["thermo"][k], ref["thermo"][k])
        for k in range(2):
            assert abs(r["r"][k] - ref["r"][k]) <= RTOL * abs(ref["r"][k]), (name, k)
        if r["imb"] is not None:
            assert r["imb"] < 1.2, (name, r["imb"])
        print(f"{name} vs brick: {worst}, thermo {r['thermo']} vs {ref['thermo']}")


# ------------------------------------------------------------------ changes between runs

def fresh_from(d, state, out, np_=1, steps=5):
    """a new process set up from a saved state (its box, positions, v, rho, u, G, S):
    then `steps` steps, saved as `out` (by the saved state's atom IDs)"""
    s = json.load(open(os.path.join(d, state)))
    n = len(s["id"])
    pos = np.array(s["x"]).reshape(-1, 3)
    lo, hi, xy, yz, xz = s["box"]
    write_data(os.path.join(d, "fresh.data"), pos, (lo, hi, xy, xz, yz),
               np.array(s["v"]).reshape(-1, 3))
    # (the data file numbers the atoms 1..n in the saved order)
    json.dump({**s, "id": list(range(1, n + 1))}, open(os.path.join(d, "fresh.json"), "w"))
    drive(d, f"lmp.commands_string({head('fresh.data')!r})\nset_state('fresh.json')\n"
             f"lmp.command('run {steps}')\nsave({out!r})\n", np_)
    r = load(d, out)
    r["id"] = np.array(s["id"])[r["id"] - 1]
    order = r["id"].argsort()
    return {k: (v[order] if isinstance(v, np.ndarray) else v) for k, v in r.items()}


def changed_then_run(d, change, np_=2, steps=5):
    """run `steps`, make the change, save the state ('changed.json'), run `steps`"""
    standard(d, "after.json", f"lmp.command('run {steps}')\nlmp.commands_string({change!r})\n"
                              "save('changed.json')\n" f"lmp.command('run {steps}')", np_)
    return load(d, "changed.json"), load(d, "after.json")


def min_image(dx, box):
    L = np.array(box[1]) - np.array(box[0])
    return dx - L * np.round(dx / L)


# Catches: a pair or fix that keeps the box (or the cluster grid, or per-atom storage)
# of the previous run, or that reads atoms by a count or an index that delete_atoms
# and change_box invalidate: the run after the change then differs from a fresh
# set-up of the same state.
@pytest.mark.parametrize("change", [
    "change_box all x scale 1.02 y scale 0.99 z final 0 6.1 remap",
    "change_box all triclinic\nchange_box all xy final 0.4 yz final -0.3 remap",
    "region gone block INF INF 2 3.5 INF INF\ndelete_atoms region gone compress no",
    "region gone block INF INF 2 3.5 INF INF\ndelete_atoms region gone",
], ids=["change_box scale", "change_box triclinic tilt", "delete_atoms", "delete_atoms compress"])
def test_change_between_runs_same_as_fresh_setup(tmp_path, change):
    d = str(tmp_path)
    block(d)
    changed, after = changed_then_run(d, change)
    if "delete" in change:
        assert len(changed["id"]) < 216 and len(changed["id"]) > 150
    else:
        assert changed["box"] != json.load(open(os.path.join(d, "block.json"))).get("box")
    ref = fresh_from(d, "changed.json", "fresh_after.json")
    worst = assert_same(after, ref, what=change)
    dx = min_image(after["x"] - ref["x"], after["box"])
    assert np.abs(dx).max() < 1e-10, np.abs(dx).max()
    assert np.abs(after["v"] - changed["v"]).max() > 1e-3      # the run did something
    print(f"{change!r}: run after the change vs fresh set-up: {worst}")


# Catches: a data file that loses or rounds a field the next run needs, and (2022+)
# G and S not carried by the carrier fixes.
def test_write_data_read_data_between_runs(tmp_path):
    d = str(tmp_path)
    block(d)
    carriers = ""
    if LAMMPS_VERSION >= 20220623:
        carriers = ("fix asphG all property/atom " + " ".join(f"d_asph_G{i}{j}" for i in "123"
                                                             for j in "123") + "\n"
                    "fix asphS all property/atom d_asph_Sxx d_asph_Syy d_asph_Szz d_asph_Sxy "
                    "d_asph_Sxz d_asph_Syz\n")
    changed, after = changed_then_run(d, carriers + "write_data w.data")
    if carriers:
        # the file alone: G and S from its sections (2022+)
        pass
    # (LAMMPS 2021: data files cannot carry G and S; set again from the saved state)
    hd = head("w.data")
    if carriers:
        hd = hd.replace("read_data w.data", carriers + "read_data w.data fix asphG NULL asphG "
                        "fix asphS NULL asphS")
    drive(d, f"lmp.commands_string({hd!r})\n"
             + ("" if carriers else "set_state('changed.json')\n")
             # (run 0: the carriers fill G and S at LAMMPS' init; a run start like run 5's)
             + "lmp.command('run 0')\nsave('read.json')\nlmp.command('run 5')\n"
             "save('read_after.json')\n", 2)
    read, ref = load(d, "read.json"), load(d, "read_after.json")
    # the round trip: every field exact
    for f in ("x", "v", "rho", "esph", "smd_data_9", "smd_stress"):
        assert np.array_equal(read[f], changed[f]), f
    worst = assert_same(ref, after, what="continued after read_data")
    print(f"continued after write_data/read_data vs in the writing process: {worst}")


# Catches: fix asph state that a run start does not rebuild (run every's chunks are
# run starts), and with `pre no` a run start where there is none.
def test_run_every(tmp_path):
    d = str(tmp_path)
    block(d)
    r = standard_many(d, {"every.json": "lmp.command('run 20 every 5 NULL')",
                          "chunks.json": "for k in range(4): lmp.command('run 5')",
                          "every_pre.json": "lmp.command('run 20 pre no post no every 5 NULL')",
                          "one.json": "lmp.command('run 20')"}, 2)
    every, chunks, every_pre, one = (r[k] for k in ("every.json", "chunks.json",
                                                     "every_pre.json", "one.json"))
    assert every["step"] == chunks["step"] == one["step"] == 20
    w1 = assert_same(every, chunks, rtol=1e-13, what="run every vs 4 runs")
    w2 = assert_same(every_pre, one, rtol=1e-13, what="run every pre no vs one run")
    # (a run start re-evaluates the rates: the two pairs differ)
    assert rel(every["v"], one["v"]) > 1e-12
    print(f"run 20 every 5 vs 4 x run 5: {w1}\nrun 20 every 5 pre no post no vs run 20: {w2}")


def read_dump(path):
    """{step: {column: array by atom ID}} of a custom dump"""
    snaps, lines, k = {}, open(path).read().split("\n"), 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step, n = int(lines[k + 1]), int(lines[k + 3])
            j = next(i for i in range(k, len(lines)) if lines[i].startswith("ITEM: ATOMS"))
            cols = lines[j].split()[2:]
            a = np.array([[float(x) for x in l.split()] for l in lines[j + 1:j + 1 + n]])
            a = a[a[:, cols.index("id")].argsort()]
            snaps[step] = {c: a[:, i] for i, c in enumerate(cols)}
            k = j + 1 + n
        else:
            k += 1
    return snaps


# Catches: a rerun whose forces are not those of its snapshot (stale clusters or
# ghosts, vest of an earlier snapshot), or that fails with the package's styles.
def test_rerun_gives_the_forces_of_each_snapshot(tmp_path):
    """rerun reads x and v from a dump; rho, u, S, G are the ones in memory (a dump
    does not carry them) and vest = v, as at a run start. So its forces at a snapshot
    are those of a `run 0` set up from the snapshot's x, v and the state in memory;
    at the first snapshot, those of the run that wrote the dump."""
    d = str(tmp_path)
    block(d)
    dump = ("dump w all custom 5 run.dump id x y z vx vy vz fx fy fz\n"
            "dump_modify w format float %.17g")
    standard(d, "run.json", f"lmp.commands_string({dump!r})\nlmp.command('run 10')", 2)
    rdump = ("dump r all custom 5 rerun.dump id fx fy fz\ndump_modify r format float %.17g\n"
             "rerun run.dump dump x y z vx vy vz")
    standard(d, "rerun.json", f"lmp.commands_string({rdump!r})", 2)
    a, b = read_dump(os.path.join(d, "run.dump")), read_dump(os.path.join(d, "rerun.dump"))
    assert sorted(b) == [0, 5, 10]
    f = lambda s: np.stack([s["fx"], s["fy"], s["fz"]], 1)
    assert rel(f(b[0]), f(a[0])) < RTOL
    # the snapshot at step 10 as a fresh set-up with the initial rho, u, S, G
    st = json.load(open(os.path.join(d, "block.json")))
    pos = np.stack([a[10][c] for c in "xyz"], 1)
    vel = np.stack([a[10][c] for c in ("vx", "vy", "vz")], 1)
    write_data(os.path.join(d, "snap.data"), pos, ([0.0] * 3, [6.0] * 3, 0, 0, 0), vel)
    json.dump({**st, "v": vel.ravel().tolist()}, open(os.path.join(d, "snap.json"), "w"))
    drive(d, f"lmp.commands_string({head('snap.data')!r})\nset_state('snap.json')\n"
             "lmp.command('run 0')\nsave('snap0.json')\n", 1)
    snap = load(d, "snap0.json")
    err = rel(f(b[10]), snap["f"])
    assert err < RTOL, err
    # (and not those of the run, whose rho, u, S, G had evolved)
    assert rel(f(b[10]), f(a[10])) > 1e-6
    print(f"rerun at step 10 vs run 0 of the snapshot: {err:.3g}; vs the run's forces: "
          f"{rel(f(b[10]), f(a[10])):.3g}")


# ------------------------------------------------------------------ empty groups

SLIDE = """units micro
atom_style asph
atom_modify map array
boundary p p f
comm_modify vel yes
lattice sc 1.0
region box block 0 4 0 4 -0.5 4.5
create_box 2 box
region rsub block 0 4 0 4 -0.1 1.1
region rsl block 1 2.9 1 2.9 1.9 3.1
create_atoms 1 region rsub
create_atoms 2 region rsl
mass * 1.061
group slider type 2
region top block INF INF INF INF 0.9 1.1
group subtop region top
group none empty
asph_shape all 0.8 0.8 0.6 10 20 30 rho 1.061 u 1.0
pair_style asph shear 100
pair_coeff * * 6.0
velocity all create 0.01 5 dist gaussian
neigh_modify delay 0 every 1 check yes
timestep 0.002
fix int all asph
fix spr slider tribo/spring 104 0.5 load 5
fix con slider tribo/contact subtop 20.8 20.8 20.8 1.0428
thermo_modify format float %.17g
"""

# the fixes and computes of the package on the empty group `none`, and what each does
EMPTY_OK = {
    "fix tribo/damp": ("fix e none tribo/damp 20 0.5 0 0", "f_e", [0.0]),
    "compute tribo/friction": ("compute e none tribo/friction spr con", "c_e[1] c_e[2] c_e[3]",
                               [0.0, 0.0, 0.0]),
    "compute tribo/energy": ("compute e none tribo/energy spr con int", "c_e[4] c_e[5]",
                             [0.0, 0.0]),
    "compute asph/atom": ("compute e none asph/atom\ncompute r all reduce sum c_e[1] c_e[10]",
                          "c_r[1] c_r[2]", [0.0, 0.0]),
}
EMPTY_ERROR = {
    "fix asph": ("fix int2 none asph", r"fix asph int2: group none has no atoms"),
    "fix tribo/spring": ("fix e none tribo/spring 104 0.5", r"fix tribo/spring: group none has no atoms"),
    "fix tribo/contact": ("fix e none tribo/contact subtop 1 1 1 1",
                          r"fix tribo/contact: group none has no atoms"),
    "fix tribo/contact group2": ("fix e slider tribo/contact none 1 1 1 1",
                                 r"fix tribo/contact: group2 none has no atoms"),
}


def thermo_rows(out, cols):
    """the thermo rows (numbers) printed under the header that starts with Step"""
    lines = out.splitlines()
    k = max(i for i, l in enumerate(lines) if l.split()[:1] == ["Step"])
    rows = []
    for l in lines[k + 1:]:
        w = l.split()
        if not w or not re.match(r"^-?\d", w[0]):
            break
        rows.append([float(x) for x in w])
    return np.array(rows)


# Catches: a division by the empty group's size (NaN output), a hang or crash on an
# empty group, and an empty-group fix that still changes the run.
def test_every_fix_and_compute_on_an_empty_group(tmp_path):
    """on 2 ranks, the fixes and computes that take an empty group all at once; each
    that refuses one alone, on 1 rank"""
    base = run_lmp(SLIDE + "thermo_style custom step ke pe press\nrun 6\n", np=2,
                   cwd=str(tmp_path))
    assert base.returncode == 0, base.out[-2000:]
    ref = thermo_rows(base.out, 4)
    cmds = "\n".join(c.replace(" e ", f" e{k} ").replace("c_e[", f"c_e{k}[")
                     for k, (c, _, _) in enumerate(EMPTY_OK.values()))
    cols = " ".join(c.replace("_e", f"_e{k}") for k, (_, c, _) in enumerate(EMPTY_OK.values()))
    want = [w for _, _, ws in EMPTY_OK.values() for w in ws]
    p = run_lmp(SLIDE + cmds + f"\nthermo_style custom step ke pe press {cols}\nrun 6\n",
                np=2, cwd=str(tmp_path))
    assert p.returncode == 0 and "ERROR" not in p.out, p.out[-2000:]
    rows = thermo_rows(p.out, 4 + len(want))
    assert len(rows) == len(ref) == 2 and rows.shape[1] == 4 + len(want), rows
    assert np.array_equal(rows[:, :4], ref), "a fix or compute on an empty group changed the run"
    assert np.array_equal(rows[:, 4:], np.tile(want, (len(rows), 1))), (cols, rows[:, 4:])
    for name, (cmd, pattern) in EMPTY_ERROR.items():
        expect_error(SLIDE + cmd + "\nrun 0\n", pattern, cwd=str(tmp_path))
