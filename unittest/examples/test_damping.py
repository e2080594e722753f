"""The switch -var damping of examples/common (in.slide) on examples/smooth's small
system: `all` (the default, the paper's eq. 17 on every particle) repeats the reference
log to round-off; `boundary` puts the PT springs and the slider's damping (both in x and
y only) on the slider's top layer and the substrate's damping on its lowest mobile layer,
exactly those atoms, and leaves the slider free in z on its contacts; a bad value, and
a load the contacts cannot carry, stop with a clear error.

Run it alone with
    PYTHONPATH=build/python:tools:unittest ASPHTRIBO_LMP_ASPH=build/lmp_asph \\
        python3 -m pytest -q unittest/examples/test_damping.py
"""

import os
import re
import shutil
import subprocess

import numpy as np
import pytest

from asph_testutil import (LMP_ASPH, SOURCE, assert_thermo_close, clean_env, mpi_prefix,
                           run_smooth_example)

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = SOURCE or os.path.dirname(os.path.dirname(HERE))
EX = os.path.join(SRC, "examples")
DATA = os.path.join(EX, "smooth", "smooth-small.data")
REFLOG = os.path.join(EX, "smooth", "log.16Dec26.smooth.g++.2")
LC = 0.7373    # |l_c|, the layer spacing, um

# a boundary run as short as it can be: stage 1 of 10 steps (it need not converge for
# these checks), 2 steps of stage 2, 2 steps of sliding; the paper's load per particle
SHORT = ("damping", "boundary", "load", 284, "teqb", 10, "neq", 2, "slide", 0.0006,
         "rsteps", 0, "every", 1)


def tables(log):
    from asphtribo_tools.analysis import read_log
    return [t for t in read_log(log) if len(t["data"])]


def atoms(path=DATA):
    """id, type, z of every atom of a data file (atom_style asph: id type rho ... x y z
    in columns 5-7, as asph-build writes them)"""
    lines = open(path).read().splitlines()
    i = lines.index("Atoms # asph") + 2
    rows = []
    while i < len(lines) and lines[i].strip():
        rows.append(lines[i].split())
        i += 1
    return (np.array([int(r[0]) for r in rows]), np.array([int(r[1]) for r in rows]),
            np.array([float(r[6]) for r in rows]))


def run_fail(workdir, args):
    """in.smooth with -var args in workdir: (exit status, log text)"""
    os.makedirs(workdir, exist_ok=True)
    for f in ("smooth-small.data", "smooth-small.groups", "in.smooth"):
        shutil.copy(os.path.join(EX, "smooth", f), workdir)
    cmd = mpi_prefix(1) + [LMP_ASPH, "-in", "in.smooth", "-var", "common",
                           os.path.join(EX, "common"), "-var", "pot",
                           os.path.join(SRC, "potentials", "SiO2_alpha.asph"),
                           "-log", "log.run", "-screen", "none"]
    for k, v in zip(args[::2], args[1::2]):
        cmd += ["-var", k, str(v)]
    p = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, timeout=300,
                       env=clean_env())
    return p.returncode, open(os.path.join(workdir, "log.run")).read()


def echoed(log, fix_id):
    """the arguments after `fix ID` of the last, fully expanded echo of that fix command"""
    lines = [l.split() for l in open(log).read().splitlines()
             if re.match(r"fix\s+%s\s" % fix_id, l) and "$" not in l]
    return lines[-1][2:]


def test_all_repeats_the_reference_log(tmp_path):
    """-var damping all given explicitly: the first 0.05 us of sliding (and the two
    preparation stages) repeat the reference log made before the switch existed, row by
    row to round-off (1e-7), on its 2 ranks. Catches any change that the switch makes to
    the paper's damping: another group, component, fix order or preparation."""
    log = run_smooth_example(str(tmp_path), ("damping", "all", "slide", 0.05, "rsteps", 0),
                             np=2, log="log.all")
    assert echoed(log, "spr") == ["slider", "tribo/spring", "104", "50", "load", "10000"]
    assert echoed(log, "dsl") == ["slider", "tribo/damp", "1000", "50", "0", "0",
                                      "integrate", "exact"]
    assert echoed(log, "dsb")[0] == "substrate_mobile"
    assert_thermo_close(tables(log), tables(REFLOG))


@pytest.fixture(scope="module")
def boundary(tmp_path_factory):
    d = str(tmp_path_factory.mktemp("boundary"))
    with open(os.path.join(d, "in.groups"), "w") as f:
        f.write("include in.smooth\n"
                "write_dump slider_anchor custom anchor.ids id modify sort id\n"
                "write_dump substrate_base custom base.ids id modify sort id\n")
    run_smooth_example(d, SHORT, np=1, inp="in.groups", log="log.boundary")
    return d


def ids(path):
    return sorted(int(l) for l in open(path).read().split("ITEM: ATOMS id")[1].split())


def test_boundary_groups_are_exactly_the_boundary_layers(boundary):
    """The anchored and damped slider atoms are the slider's top layer (its atoms within
    |l_c|/2 of its highest), the substrate's damped atoms its lowest mobile layer: the
    ids from the data file, 64 = 8 x 8 and 192 = 16 x 12 (one layer of each body)."""
    i, t, z = atoms()
    sl, sub = np.isin(t, (4, 5)), np.isin(t, (1, 2))
    top = sorted(i[sl & (z > z[sl].max() - LC / 2)])
    base = sorted(i[sub & (z < z[sub].min() + LC / 2)])
    assert (len(top), len(base)) == (64, 192)
    assert ids(os.path.join(boundary, "anchor.ids")) == top
    assert ids(os.path.join(boundary, "base.ids")) == base


def test_boundary_fixes_act_on_those_groups_in_x_and_y(boundary):
    """While sliding: the springs and the slider's damping on slider_anchor, in x and y
    only (no z spring or damping: the slider is free in z), the substrate's damping on
    substrate_base; the load by fix addforce on every slider atom (-284/256 nN), and the
    slider's height and contact-layer velocity in the thermo output."""
    log = os.path.join(boundary, "log.boundary")
    assert echoed(log, "spr") == ["slider_anchor", "tribo/spring", "104", "50",
                                      "components", "xy"]
    assert echoed(log, "dsl") == ["slider_anchor", "tribo/damp", "1000", "50", "0", "0",
                                      "integrate", "exact", "components", "xy"]
    assert echoed(log, "dsb")[:2] == ["substrate_base", "tribo/damp"]
    ldb = echoed(log, "ldb")
    assert ldb[:2] == ["slider", "addforce"] and float(ldb[4]) == pytest.approx(-284 / 256)
    last = tables(log)[-1]
    assert {"v_zsl", "v_zsc", "v_zbc", "v_vxc"} <= set(last["columns"])


def test_boundary_prep_rests_the_slider_on_its_contacts(tmp_path):
    """Stage 1 of the boundary preparation (the slider rigid on its contacts, no z
    springs) ends with the whole load on the contacts: F_nor over the whole slider =
    284 nN to 1e-6, with the default teqb. Catches a stage that leaves z springs on
    (F_nor < load), or a damping too weak or too strong to settle in teqb steps."""
    args = list(SHORT)
    k = args.index("teqb")
    del args[k:k + 2]
    log = run_smooth_example(str(tmp_path), args, np=1, log="log.prep")
    t = tables(log)[0]
    fall = t["data"][-1, t["columns"].index("c_fall[2]")]
    assert fall == pytest.approx(284, rel=1e-6)


def test_bad_value_is_an_error(tmp_path):
    rc, log = run_fail(str(tmp_path), ("damping", "edges"))
    assert rc != 0
    assert "ERROR: -var damping edges: must be all or boundary" in log


def test_load_beyond_the_contacts_is_an_error(tmp_path):
    """10 uN on the 64 contact-layer particles of the boundary slider (156 nN each, the
    contact springs give at most about K_x r_cut = 21.7 nN per pair): the slider goes
    through the substrate in stage 1, and the run stops saying so (not with LAMMPS'
    "Lost atoms" when it falls out of the box)."""
    rc, log = run_fail(str(tmp_path), ("damping", "boundary", "load", 10000, "neq", 2,
                                       "slide", 0.0006, "rsteps", 0))
    assert rc != 0
    assert re.search(r"ERROR: -var damping boundary: no contact pairs left after stage 1", log)
