"""atom_style asph on 1, 2 and 4 MPI ranks: ghosts carry their owners' values,
migration keeps every field, restart files are rank-count independent."""

import glob

import pytest

from asph_testutil import run_python

# Every field is a known function of the atom ID, so any rank can check any
# atom, owned or ghost, without communication.
CODE = r'''
import sys
import numpy as np, asphtribo
from lammps import lammps

def f(t):
    t = np.asarray(t, dtype=float)[:, None]
    G = np.concatenate([0.2 + 1e-3 * t, 0.01 * np.sin(t), 0.02 * np.cos(t),
                        0.01 * np.sin(t), 0.3 + 0 * t, 0.03 * np.sin(2 * t),
                        0.02 * np.cos(t), 0.03 * np.sin(2 * t), 0.4 + 0 * t], axis=1)
    S = np.concatenate([np.sin(t + k) for k in range(6)], axis=1)
    return {"rho": 2.0 + 1e-3 * t[:, 0], "esph": 0.5 * t[:, 0], "smd_data_9": G,
            "smd_stress": S, "x0": np.concatenate([t, 2 * t, 3 * t], axis=1)}

lmp = asphtribo.load(lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"]))
me = lmp.extract_setting("world_rank") if hasattr(lmp, "extract_setting") else 0
lmp.commands_string("""
units micro
atom_style asph
atom_modify map array
comm_modify vel yes cutoff 2.5
lattice sc 1.0
region box block 0 6 0 6 0 6
create_box 1 box
create_atoms 1 box
mass 1 1.061
velocity all create 50.0 87287 loop geom
""")

def fields(n):
    return {k: lmp.numpy.extract_atom(k, nelem=n) for k in f([1])}

def set_owned():
    n = lmp.extract_global("nlocal")
    tag = lmp.numpy.extract_atom("id", nelem=n)
    for k, v in f(tag).items():
        lmp.numpy.extract_atom(k, nelem=n)[:] = v

def check(what):
    nl, ng = lmp.extract_global("nlocal"), lmp.extract_global("nghost")
    tag = lmp.numpy.extract_atom("id", nelem=nl + ng)
    ref = f(tag)
    for k, arr in fields(nl + ng).items():
        arr = np.asarray(arr).reshape(ref[k].shape)
        bad = np.nonzero(np.any((arr != ref[k]).reshape(len(tag), -1), axis=1))[0]
        if len(bad):
            print("FAIL", what, k, "atom", tag[bad[0]], "owned" if bad[0] < nl else "ghost")
            sys.exit(1)
    return nl, ng

set_owned()
lmp.command("pair_style zero 2.5")
lmp.command("pair_coeff * *")
lmp.command("run 0")
nl, ng = check("after setup")
assert ng > 0
before = set(lmp.numpy.extract_atom("id", nelem=nl).tolist())
# move atoms across sub-domains (periodic), re-neighbouring every step
lmp.commands_string("fix 1 all nve\nneighbor 0.3 bin\nneigh_modify every 1 delay 0 check no\ntimestep 0.01\nrun 200")
nl2, ng2 = check("after migration")
stayed = len(before & set(lmp.numpy.extract_atom("id", nelem=nl2).tolist()))
lmp.command("write_restart mpi.restart")
n_all = lmp.get_natoms()
open("rank%d.txt" % me, "w").write("%d %d %d %d %d %d %d" % (me, nl, ng, nl2, ng2, int(n_all), stayed))
lmp.close()
'''

READBACK = r'''
import numpy as np, asphtribo
from lammps import lammps
lmp = asphtribo.load(lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"]))
lmp.commands_string("atom_modify map array\nread_restart mpi.restart")
tag = lmp.numpy.extract_atom("id")
o = np.argsort(tag)
out = {k: np.array(lmp.numpy.extract_atom(k))[o] for k in ("rho", "esph", "smd_data_9", "smd_stress", "x0", "x", "v")}
np.savez("state.npz", **out)
print("READBACK", len(tag))
'''


def rank_lines(p, nranks):
    """Per rank: [rank, nlocal, nghost, nlocal after, nghost after, natoms, kept]."""
    files = sorted(glob.glob(p.cwd + "/rank*.txt"))
    assert len(files) == nranks, p.out[-3000:]
    return [[None] + open(f).read().split() for f in files]


def run_ranks(np_):
    p = run_python(CODE, np=np_)
    assert p.returncode == 0, p.out[-3000:]
    lines = rank_lines(p, np_)
    assert sum(int(l[4]) for l in lines) == 216        # every atom still owned once
    assert all(int(l[6]) == 216 for l in lines)
    return p


@pytest.mark.parametrize("nranks", [1, 2, 4])
def test_ghosts_equal_owners_and_migration_keeps_fields(nranks):
    p = run_ranks(nranks)
    if nranks > 1:
        # atoms really changed owner: not every rank kept all the atoms it had
        lines = rank_lines(p, nranks)
        assert sum(int(l[7]) for l in lines) < 216, p.out[-2000:]


def test_restart_written_on_4_ranks_reads_the_same_on_1():
    import numpy as np
    p4 = run_python(CODE, np=4)
    assert p4.returncode == 0, p4.out[-3000:]
    r4 = run_python(READBACK, cwd=p4.cwd)
    assert r4.returncode == 0, r4.out[-3000:]
    a = dict(np.load(p4.cwd + "/state.npz"))
    p1 = run_python(CODE, np=1)
    r1 = run_python(READBACK, cwd=p1.cwd)
    assert r1.returncode == 0, r1.out[-3000:]
    b = dict(np.load(p1.cwd + "/state.npz"))
    for k in ("rho", "esph", "smd_data_9", "smd_stress", "x0"):
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)
    # positions and velocities: create_atoms numbers atoms in a rank-dependent
    # order, so match atoms by the lattice site they started at
    def by_site(s):
        site = np.mod(np.round(s["x"]), 6.0)
        return np.lexsort(site.T[::-1])
    ia, ib = by_site(a), by_site(b)
    d = a["x"][ia] - b["x"][ib]
    d -= 6.0 * np.round(d / 6.0)          # the same point, wrapped either way
    np.testing.assert_allclose(d, 0.0, rtol=0, atol=1e-9)
    np.testing.assert_allclose(a["v"][ia], b["v"][ib], rtol=0, atol=1e-9)
