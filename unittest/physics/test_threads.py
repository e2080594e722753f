"""pair_style asph on 2 OpenMP threads gives the 1-thread trajectory (to round-off) and
repeats itself bit for bit; the per-pair virial (per-atom virial, and the global one
without fdotr, i.e. newton off) runs on every thread in each ISA's vector loop and
agrees with LAMMPS' f.r virial.

The system is test_parallel's block (anisotropic, rotated, random S, rho, u, v). The
thread count comes from the keyword threads (so that the test runs the same in a LAMMPS
built without OpenMP), the loop from the keyword isa, each that the CPU has; asking
for one it lacks is an error (test_vector_loops.py), so the loop named is the loop
that ran. Without the keyword the count is LAMMPS' own (test_thread_count_source)."""

import json
import os
import re

import numpy as np
import pytest

from asph_testutil import ISAS, TEST_PRECISION, free_block, run_lmp, run_python
from test_parallel import DRIVER, FIELDS, assert_same, load, script_head, write_block

VIRIAL_BODY = r'''
lmp.commands_string(%(head)r)
set_GS()
lmp.commands_string("""
compute sa all stress/atom NULL virial
compute ssum all reduce sum c_sa[1] c_sa[2] c_sa[3] c_sa[4] c_sa[5] c_sa[6]
compute pv all pressure NULL virial
thermo_style custom step c_ssum[1] c_ssum[2] c_ssum[3] c_ssum[4] c_ssum[5] c_ssum[6] &
  c_pv[1] c_pv[2] c_pv[3] c_pv[4] c_pv[5] c_pv[6] vol
thermo 5
run 10
""")
from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR
vol = lmp.get_thermo("vol")
# both invoked on the last step by thermo, so these are that step's values
ssum = lmp.numpy.extract_compute("ssum", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)
pv = lmp.numpy.extract_compute("pv", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)
out = {"ssum": list(map(float, ssum)), "pv": [float(p) * vol for p in pv]}
if lmp.extract_setting("world_size") == 1:
    from lammps import LMP_STYLE_ATOM, LMP_TYPE_ARRAY
    n = lmp.extract_global("nlocal")
    tag = lmp.numpy.extract_atom("id", nelem=n)
    sa = np.array(lmp.numpy.extract_compute("sa", LMP_STYLE_ATOM, LMP_TYPE_ARRAY))[:n]
    out["sa"] = sa[np.argsort(tag)].tolist()
if me == 0:
    json.dump(out, open(%(name)r, "w"))
'''


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    d = str(tmp_path_factory.mktemp("threads"))
    write_block(d)
    return d


def head(newton, threads, isa="auto"):
    return script_head(newton, pair=f"pair_style asph shear 100 threads {threads} isa {isa} "
                                    f"precision {TEST_PRECISION}\npair_coeff 1 1 5.0")


def drive(d, body, np_=1):
    p = run_python(DRIVER % {"fields": FIELDS, "body": body}, np=np_, cwd=d)
    assert p.returncode == 0, p.out[-3000:]
    return p


def trajectory(d, newton, threads, name):
    body = f"lmp.commands_string({head(newton, threads)!r})\nset_GS()\n" \
           f"lmp.command('run 0')\nsave('start_' + {name!r})\n" \
           f"lmp.command('run 20')\nsave({name!r})"
    drive(d, body)
    return load(d, name) | {"start": load(d, "start_" + name)}


# Catches: a thread's j-side sums lost or added twice (per-thread buffers), races in
# the reduction, a thread count that changes more than the order of the sums, and
# (newton off) the per-pair virial path no longer agreeing on 2 threads.
@pytest.mark.parametrize("newton", ["on", "off"])
def test_two_threads_same_trajectory(workdir, newton):
    one = trajectory(workdir, newton, 1, f"t1_{newton}.json")
    two = trajectory(workdir, newton, 2, f"t2_{newton}.json")
    assert_same(one, two, what=f"2 threads, newton {newton}")
    # a fixed assignment of clusters to threads: the same thread count repeats exactly
    again = trajectory(workdir, newton, 2, f"t2b_{newton}.json")
    for f, _, _ in FIELDS:
        assert np.array_equal(two[f], again[f]), f"2 threads do not repeat: {f}"
    # the state must change: the comparison is not between two unchanged states
    for f in ("x", "v", "smd_data_9", "smd_stress"):
        assert np.abs(one[f] - one["start"][f]).max() > 1e-6 * np.abs(one[f]).max(), f


def virial(d, newton, threads, isa="auto", np_=1):
    name = f"vir_{newton}_{threads}_{isa}_{np_}.json"
    drive(d, VIRIAL_BODY % {"head": head(newton, threads, isa), "name": name}, np_)
    out = json.load(open(os.path.join(d, name)))
    return {k: np.array(v) for k, v in out.items()}


# Catches: a per-pair virial that differs from f.r (a wrong component, a missing half,
# the ghost j side counted on both ranks or on neither), a per-atom virial that a second
# thread changes, and an ISA whose vector loop tallies differently.
@pytest.mark.parametrize("isa", ISAS)
@pytest.mark.parametrize("newton", ["on", "off"])
def test_per_pair_virial_on_threads(workdir, newton, isa):
    one = virial(workdir, newton, 1, isa)
    two = virial(workdir, newton, 2, isa)
    scale = np.abs(one["pv"]).max()
    assert scale > 0
    for r in (one, two):
        # sum of the per-atom virial (stress/atom, -r f) against the global one
        # (newton on: LAMMPS' f.r over owned and ghost atoms; off: the per-pair tally)
        assert np.abs(r["ssum"] + r["pv"]).max() < 1e-10 * scale, (r["ssum"], r["pv"])
    sa_scale = np.abs(one["sa"]).max()
    assert np.abs(one["sa"] - two["sa"]).max() < 1e-10 * sa_scale
    # an off-diagonal component is not trivially zero in this block
    assert np.abs(one["pv"][3:]).max() > 1e-3 * scale


# Catches: the per-atom virial of ghost atoms (newton on) not reaching their owners,
# or the ghost pairs' share counted on both ranks (newton off), with 2 threads per rank.
@pytest.mark.parametrize("newton", ["on", "off"])
def test_per_pair_virial_two_ranks(workdir, newton):
    one = virial(workdir, newton, 1)
    two = virial(workdir, newton, 2, np_=2)
    scale = np.abs(one["pv"]).max()
    assert np.abs(two["ssum"] + two["pv"]).max() < 1e-10 * scale
    assert np.abs(two["pv"] - one["pv"]).max() < 1e-10 * scale


COUNT = re.compile(r"pair_style asph: vector loop: \w+, precision \w+, (\d+) OpenMP thread\(s\) "
                   r"per MPI rank \(isa auto; threads (from keyword threads|as LAMMPS counts them)\)")


# Catches: a default thread count other than LAMMPS' own per MPI rank (comm->nthreads,
# which LAMMPS prints at the end of a run: package omp or OMP_NUM_THREADS as a LAMMPS
# built with OpenMP reads it, 1 in one built without), OMP_NUM_THREADS ignored without
# a word, the keyword not taking precedence, and a log that does not say the count.
@pytest.mark.parametrize("keyword,env", [("", "2"), ("threads 2", "1"), ("threads 1", "2")])
def test_thread_count_source(keyword, env, tmp_path):
    p = run_lmp(free_block(4) + "asph_shape all 0.8 0.8 0.8 0 0 0 rho 1.061 u 10\n"
                f"pair_style asph shear 100 {keyword}\npair_coeff 1 1 5.0\nfix int all asph\n"
                "timestep 0.001\nrun 1\n", cwd=str(tmp_path), env={"OMP_NUM_THREADS": env})
    assert p.returncode == 0, p.out[-2000:]
    # (a LAMMPS built without OpenMP: "x no OpenMP threads")
    lammps = re.search(r"MPI tasks x (\d+|no) OpenMP threads", p.out).group(1)
    lammps = 1 if lammps == "no" else int(lammps)
    count, source = COUNT.search(p.out).groups()
    warned = "WARNING: pair_style asph: OMP_NUM_THREADS = 2 but LAMMPS runs 1 thread" in p.out
    if keyword:
        assert (int(count), source) == (int(keyword.split()[1]), "from keyword threads")
        assert not warned
    else:
        assert (int(count), source) == (lammps, "as LAMMPS counts them")
        # a LAMMPS built without OpenMP does not read the variable: said so
        assert warned == (lammps == 1), p.out[-2000:]
