"""Run-time faults are detected by fix asph, not propagated: a NaN or Inf in f, x, v,
rho, u, S or G, a G that is not positive definite, rho <= 0, an atom leaving the box
through a fixed boundary, and a time step above the CFL estimate (dtcheck). Each
stops the run with a LAMMPS ERROR that names the quantity, the atom ID and the step;
with `faults warn` the fix warns, counts (f_ID[4]) and goes on.

Faults are injected through the Python module between runs (with `run N pre no`
the fix's own check at the next step sees them; with a normal run start the setup
checks of pair_style asph or fix asph do), or arise in a run (an Inf force from fix
addforce, a time step far too large, an atom shot out of the box). Each kind runs on
1 rank and on 2, where the faulty atom is one that rank 1 owns: the error comes from
that rank and stops both.

Catches: a NaN that runs on silently into the output, a crash instead of a message,
a message without the atom or the step, a hang when the fault is on another rank."""

import re

import pytest

from asph_testutil import run_lmp, run_python

BOX = """units micro
atom_style asph
atom_modify map array
boundary {bnd}
comm_modify vel yes
lattice sc 1.0
region box block {lo} {hi} {lo} {hi} {lo} {hi}
create_box 1 box
region inner block 0 3 0 3 0 3
create_atoms 1 region inner
mass * 1.061
asph_shape all 0.8 0.8 0.8 0 0 0 rho 1.061 u 1.0
pair_style asph shear 100
pair_coeff * * 4.5
timestep 0.001
"""
BASE = BOX.format(bnd="s s s", lo=0, hi=3)
FIXED = BOX.format(bnd="f f f", lo=-2, hi=5)
# for 2 ranks: a second block (IDs 65-128) 7 um (beyond the cutoff) along x, which rank
# 1 owns, so that a NaN there reaches no atom of rank 0 through the forces
TWO = BASE.replace("region box block 0 3 0 3 0 3", "region box block 0 13 0 3 0 3").replace(
    "create_atoms 1 region inner\n",
    "create_atoms 1 region inner\nregion far block 10 13 0 3 0 3\ncreate_atoms 1 region far\n")


def clean_failure(p, np_=1):
    """the ERROR lines of a normal error exit; on 2 ranks the error is rank 1's"""
    assert p.returncode > 0, f"expected a normal error exit, got {p.returncode}:\n" + p.out[-3000:]
    for text in ("Segmentation", "Aborted", "terminate called", "core dumped", "NO ERROR"):
        assert text not in p.out, p.out[-3000:]
    errors = [l for l in p.out.splitlines() if l.startswith("ERROR")]
    if np_ > 1:
        assert errors and all(l.startswith("ERROR on proc 1: ") for l in errors), p.out[-3000:]
    return errors


# the atom that the faults go into: ID 5 of BASE on 1 rank, on 2 ranks ID 128 of TWO,
# rank 1's (checked in the script, which stops if rank 1 does not own it)
TARGET = {1: 5, 2: 128}


def inject(stmt, run="run 3 pre no", fix="fix int all asph", tmp=None, np_=1, ids=None,
           base=None):
    """run 2 steps of `base` (BASE on 1 rank, TWO on 2), then `stmt` on the Python
    module's arrays of the rank that owns the atom (a(name)[k], k its local index) for
    each atom ID of `ids` (TARGET[np_]), then `run`; prints the faults counted (f_int[4])"""
    ids = ids or [TARGET[np_]]
    base = base or (BASE if np_ == 1 else TWO)
    code = f"""import asphtribo
import numpy as np
lmp = asphtribo.lammps(cmdargs=["-log", "none", "-nocite"])
lmp.commands_string('''{base}{fix}
thermo_style custom step f_int[4]
run 2''')
a = lmp.numpy.extract_atom
me, nprocs = lmp.extract_setting("world_rank"), lmp.extract_setting("world_size")
owned = np.array(a("id"))
for target in {ids!r}:
    for k in np.flatnonzero(owned == target):
        {stmt}
if nprocs > 1 and {TARGET[np_]} in {ids!r}:
    assert (me == nprocs - 1) == ({TARGET[np_]} in owned), "atom {TARGET[np_]} not on rank 1"
try:
    lmp.command("{run}")
except Exception as e:
    # LAMMPS 2022+ throws where 2021 calls MPI_Abort: the failing rank (only it knows,
    # and only it has the message) prints it and ends the job the way lmp does, by
    # leaving without MPI_Finalize, which makes mpirun stop the other ranks
    if nprocs > 1:
        import os
        print(str(e).rstrip(), flush=True)
        os._exit(1)
    raise
n = lmp.extract_fix("int", 0, 1, 3)
if me == 0:
    print("faults:", n)
    print("NO ERROR")
"""
    return run_python(code, cwd=tmp, np=np_, timeout=300)


FAULTS = [
    # (id, injected statement, run command, ERROR regex)
    ("u nan, run start", "a('esph')[k] = float('nan')", "run 3",
     r"fix asph: u of atom 5 is not finite at step 2 \(start of run\): u = \(nan\)"),
    ("S inf, run start", "a('smd_stress')[k][2] = float('inf')", "run 3",
     r"fix asph: S of atom 5 is not finite at step 2 \(start of run\): S = \(\S+ \S+ inf "),
    ("v inf, run start", "a('v')[k][1] = float('-inf')", "run 3",
     r"fix asph: v of atom 5 is not finite at step 2 \(start of run\): v = \(\S+ -inf \S+\)"),
    ("rho -1, run start (pair's check)", "a('rho')[k] = -1", "run 3",
     r"pair_style asph: atom 5 has rho = -1 \(must be > 0\)"),
    ("rho -1, in the run", "a('rho')[k] = -1", "run 3 pre no",
     r"fix asph: rho of atom 5 is -1(\.\d+)? at step 3 \(full-step estimate\)"),
    ("rho nan, in the run", "a('rho')[k] = float('nan')", "run 3 pre no",
     r"fix asph: rho of atom 5 is not finite at step 3 \(full-step estimate\): rho = \(nan\)"),
    ("u inf, in the run", "a('esph')[k] = float('inf')", "run 3 pre no",
     r"fix asph: u of atom 5 is not finite at step 3 \(full-step estimate\): u = \(inf\)"),
    ("G not SPD, in the run", "a('smd_data_9')[k][:] = [1, 0, 0, 0, 1, 0, 0, 0, -1]",
     "run 3 pre no",
     r"fix asph: G of atom 5 is not positive definite at step 3 \(full-step estimate\): G = \(1 "),
    ("G nan, in the run", "a('smd_data_9')[k][4] = float('nan')", "run 3 pre no",
     r"fix asph: G of atom 5 is not finite at step 3 \(full-step estimate\): G = \(.*nan"),
    ("G singular, run start (pair's check)", "a('smd_data_9')[k][:] = [1, 0, 0, 0, 1, 0, 0, 0, 0]",
     "run 3", r"pair_style asph: atom 5 has G = \(1 0 0 0 1 0 0 0 0\), which is not positive "
     r"definite"),
    ("x nan, in the run", "a('x')[k][0] = float('nan')", "run 3 pre no",
     r"fix asph: x of atom 5 is not finite at step 3"),
]


NP = pytest.mark.parametrize("np_", [1, 2], ids=["np1", "np2"])


@NP
@pytest.mark.parametrize("case", FAULTS, ids=[c[0] for c in FAULTS])
def test_injected_fault_stops_the_run(case, np_, tmp_path):
    name, stmt, run, pattern = case
    errors = clean_failure(inject(stmt, run, tmp=str(tmp_path), np_=np_), np_)
    pattern = pattern.replace("atom 5 ", f"atom {TARGET[np_]} ")
    assert any(re.search(pattern, l) for l in errors), "\n".join(errors)
    # a fault found by fix asph says how to go on
    assert all("faults warn" in l for l in errors if "fix asph:" in l)


# the force: an Inf from another fix in the middle of a run
@NP
def test_inf_force_in_the_run(np_):
    atom = TARGET[np_]
    p = run_lmp((BASE if np_ == 1 else TWO) + f"""fix int all asph
group one id {atom}
variable fz atom 1e-300^(1-3*(step>=3))
fix push one addforce 0 0 v_fz
run 10
""", np=np_, timeout=300)
    errors = clean_failure(p, np_)
    assert any(re.search(rf"fix asph: f of atom {atom} is not finite at step 3 \(end of step\): "
                         r"f = \(\S+ \S+ inf\)", l) for l in errors), "\n".join(errors)


# a time step far above the CFL estimate: by default a warning at the run start
# (the run goes on; here the block flies apart without a NaN, which no check can
# tell from a physical explosion), with dtcheck error an error that stops it (all
# ranks: the estimate is global, rank 0 reports it)
@NP
def test_time_step_too_large(np_):
    script = BASE + """velocity all create 100 1 dist gaussian
fix int all asph{}
timestep 0.5
run 20
"""
    p = run_lmp(script.format(""), np=np_, timeout=300)
    assert p.returncode == 0, p.out[-2000:]
    assert re.search(r"WARNING: fix asph: timestep 0.5 is larger than the CFL estimate 0.0333\d* "
                     r"\(C = 0.3, limited by atom \d+\)", p.out), p.out[-2000:]
    errors = clean_failure(run_lmp(script.format(" dtcheck error"), np=np_, timeout=300))
    assert any(re.search(r"^ERROR: fix asph: timestep 0.5 at step 0 is larger than the CFL "
                         r"estimate 0.0333\d* \(C = 0.3, limited by atom \d+; dtcheck error\)", l)
               for l in errors), "\n".join(errors)


# an atom through a fixed boundary: named when it crosses (LAMMPS would drop it at the
# next reneighbouring and count it at the next thermo output); atom 64 is rank 1's
@NP
def test_atom_leaving_through_a_fixed_boundary(np_):
    p = run_lmp(FIXED + """fix int all asph
velocity all set 0 0 0
group one id 64
velocity one set 0 0 1000
thermo 100
run 10
""", np=np_, timeout=300)
    errors = clean_failure(p, np_)
    assert any(re.search(r"fix asph: atom 64 left the box through the fixed boundary z at step \d+: "
                         r"z = \S+ outside \[-2, 5\)", l) for l in errors), "\n".join(errors)


@NP
def test_lammps_lost_atoms_is_an_error_by_default(np_):
    """atoms that no fix asph integrates: LAMMPS' own check (thermo_modify lost error
    is LAMMPS' default), at the next thermo output"""
    p = run_lmp(FIXED.replace("pair_style asph shear 100\npair_coeff * * 4.5\n",
                              "pair_style zero 1.0\npair_coeff * *\n") + """fix n all nve
group one id 64
velocity one set 0 0 1000
thermo 5
run 10
""", np=np_, timeout=300)
    errors = clean_failure(p)
    assert any(re.search(r"^ERROR: Lost atoms: original 64 current 63", l) for l in errors), \
        "\n".join(errors)


# Catches: a count that misses faults, counts one twice, or is not summed over the
# ranks. rho = -1 in atoms 5 and 128 of TWO (on 2 ranks one on each rank), `run 3 pre
# no`: each is found twice a step (the full-step estimate and the end of the step) and
# stays negative, and nothing else is wrong: 2 x 3 x 2 = 12 faults exactly.
@NP
def test_faults_warn_counts_over_ranks(np_, tmp_path):
    p = inject("a('rho')[k] = -1", "run 3 pre no", fix="fix int all asph faults warn",
               tmp=str(tmp_path), np_=np_, ids=[5, 128], base=TWO)
    assert p.returncode == 0, p.out[-3000:]
    m = re.search(r"faults: (\S+)", p.out)
    assert m and float(m.group(1)) == 12, p.out[-2000:]
    assert "WARNING: fix asph: 12 fault(s) detected in this run (faults warn)" in p.out, \
        p.out[-2000:]
    for step in (3, 4, 5):
        for when in ("full-step estimate", "end of step"):
            assert re.search(rf"WARNING: fix asph: rho of atom 5 is -1\.\d+ at step {step} "
                             rf"\({when}\)", p.out), (step, when, p.out[-2000:])


# a NaN that spreads (every neighbour's force is NaN then): warned, counted, the run
# goes on
@NP
def test_faults_warn_counts_and_goes_on(np_, tmp_path):
    p = inject("a('esph')[k] = float('nan')", "run 3", fix="fix int all asph faults warn",
               tmp=str(tmp_path), np_=np_)
    assert p.returncode == 0, p.out[-3000:]
    atom = TARGET[np_]
    if np_ == 1:    # (on 2 ranks the atom is rank 1's)
        assert f"WARNING: fix asph: u of atom {atom} is not finite at step 2 (start of run)" \
            in p.out
    m = re.search(r"faults: (\S+)", p.out)
    n = float(m.group(1)) if m else 0
    assert n > 1, p.out[-2000:]
    assert f"WARNING: fix asph: {int(n)} fault(s) detected in this run (faults warn)" in p.out, \
        p.out[-2000:]


@NP
def test_no_fault_no_count(np_, tmp_path):
    """a healthy run: no warning, count 0"""
    p = inject("pass", "run 5", fix="fix int all asph faults warn", tmp=str(tmp_path), np_=np_)
    assert p.returncode == 0 and "faults: 0.0" in p.out, p.out[-2000:]
    assert "fault(s) detected" not in p.out and "WARNING: fix asph" not in p.out
