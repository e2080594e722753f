"""The bad-input suite: for every style and command of ASPH-TRIBO (atom_style asph,
data and restart files, pair_style asph + pair_coeff + material file, fix asph,
asph_shape, compute asph/atom, fix tribo/spring, fix tribo/damp, fix tribo/contact,
compute tribo/friction, the plugin shim) each argument missing, of the wrong type,
out of range, unknown keywords, empty or overlapping groups, a style that needs
another style without it, bad material files, truncated or corrupt data and restart
files, and a bad G set through the Python module.

The cases already in the style tests (unittest/physics/test_errors.py,
unittest/tribo/test_errors.py, unittest/shape/*, unittest/foundation/*) are imported
here and counted, not run again; this file runs only the cases they do not have.
Each case must end in a LAMMPS ERROR line matching its pattern (the command and the
value), with exit status 1 (LAMMPS' error exit): no signal, no 'Segmentation fault',
'Aborted' or 'terminate called'.

Catches: a bad input accepted silently, a crash instead of a message, a message that
does not say what is wrong."""

import inspect
import os
import re

import pytest

from asph_testutil import NATIVE_PLUGIN_CLEAR, by_version, run_lmp, run_python

import foundation.test_atom_style as fas
import foundation.test_loading as fload
import shape.test_asph_shape as fshape
import shape.test_compute_asph_atom as fcomp
from physics.test_errors import CASES as PHYSICS_CASES, GOOD, PAIR, SHAPE
from physics.test_errors import base as pbase
from physics.test_errors import not_a_number as pair_not_a_number
from tribo.test_errors import CASES as TRIBO_CASES
from tribo.test_errors import base as tbase
from tribo.test_errors import not_a_number

POT = os.path.join(os.environ.get("ASPHTRIBO_SOURCE", ""), "potentials", "SiO2_alpha.asph")
CRASH = ("Segmentation", "Aborted", "terminate called", "core dumped", "Floating point exception",
         "Bus error")


def check_clean_error(p, pattern):
    """a LAMMPS ERROR matching `pattern`, a normal non-zero exit, no crash text"""
    out = p.out
    assert p.returncode != 0, "expected failure, got success:\n" + out[-3000:]
    assert p.returncode == 1, f"exit status {p.returncode}, not 1:\n" + out[-3000:]
    for text in CRASH:
        assert text not in out, f"crash text {text!r}:\n" + out[-3000:]
    lines = [l for l in out.splitlines() if "ERROR" in l and "ORTE_ERROR_LOG" not in l]
    assert lines, "no ERROR line:\n" + out[-3000:]
    assert any(re.search(pattern, l) for l in lines), \
        "no ERROR matching %r in:\n%s" % (pattern, "\n".join(lines))


# ------------------------------------------------------------------ inputs

B2 = pbase(ntypes=2)                  # 4^3 block, 2 atom types
TB = tbase()                          # two layers, groups sub, top, none
FIX = GOOD.replace("fix int all asph\n", "")    # block + asph_shape + pair, no fix


def data_text(n=2, rho=1.061, u=1.0):
    """a valid data file of atom_style asph: n^3 atoms, spacing 1, with velocities"""
    pts = [(i, j, k) for k in range(n) for j in range(n) for i in range(n)]
    lines = ["ASPH-TRIBO bad-input test", "", f"{len(pts)} atoms", "1 atom types", ""]
    lines += [f"-0.5 {n - 0.5} {a}lo {a}hi" for a in "xyz"]
    lines += ["", "Masses", "", "1 1.061", "", "Atoms # asph", ""]
    lines += [f"{i + 1} 1 {rho} {u} {x} {y} {z} {x} {y} {z}" for i, (x, y, z) in enumerate(pts)]
    lines += ["", "Velocities", ""] + [f"{i + 1} 0.1 0.0 0.0" for i in range(len(pts))]
    return "\n".join(lines) + "\n"


DATA = data_text()
DL = DATA.splitlines(True)
AI = DL.index("Atoms # asph\n") + 2       # first Atoms line
VI = DL.index("Velocities\n") + 2         # first Velocities line


def data_line(i, col, value):
    """DATA with column `col` of line `i` replaced"""
    words = DL[i].split()
    words[col] = value
    return "".join(DL[:i]) + " ".join(words) + "\n" + "".join(DL[i + 1:])


READ = "units micro\natom_style asph\nread_data bad.data\nrun 0\n"
RESTART = "units micro\nread_restart bad.restart\nrun 0\n"
MAT_HEADER = "# DATE: 2026-12-13 UNITS: micro CONTRIBUTOR: ASPH-TRIBO developers\n"
MAT = "alpha_W 0.1\nh_cr 1.4\nalpha_Pi 2\nbeta_Pi 5\neps 0.01\nshear 4.691e7\n"
MATRUN = pbase() + "pair_style asph file mat.asph\n"

# restart files: made once per session from a good one (see restart_bytes)
# LAMMPS 2022+'s words for a cut restart file
CUT = r"Incomplete or corrupted LAMMPS restart file"
# and LAMMPS 2021's
EOF_2021 = r"Unexpected end of file while reading file '.*bad\.restart'"
RESTART_CUTS = {
    "restart: truncated to 10 bytes": (lambda r: r[:10], r"Invalid LAMMPS restart file"),
    "restart: truncated to 100 bytes": (lambda r: r[:100], by_version(EOF_2021, CUT)),
    "restart: truncated at 1/3": (lambda r: r[:len(r) // 3], by_version(EOF_2021, CUT)),
    "restart: truncated at 95%": (lambda r: r[:int(len(r) * 0.95)], by_version(EOF_2021, CUT)),
    "restart: empty": (lambda r: b"", r"Invalid LAMMPS restart file"),
    "restart: a text file": (lambda r: DATA.encode(), r"Invalid LAMMPS restart file"),
    "restart: bad magic": (lambda r: b"X" + r[1:], r"Invalid LAMMPS restart file"),
    "restart: header corrupted": (lambda r: r[:200] + bytes(b ^ 0x5a for b in r[200:260]) + r[260:],
                                  r"Invalid flag in header section of restart file"),
    "restart: random bytes": (lambda r: bytes((i * 7919 + 13) % 256 for i in range(len(r))),
                              r"Invalid LAMMPS restart file"),
}

# (id, script, ERROR regex, {file name: text}) -- the cases the style tests lack
CASES = [
    # ---- atom_style asph: data files
    ("data: missing file", "units micro\natom_style asph\nread_data nosuch.data\n",
     r"Cannot open file nosuch\.data", {}),
    ("data: empty", READ, r"Unexpected end of data file", {"bad.data": ""}),
    ("data: header only", READ, by_version(r"No atoms in data file",
                                           r"No valid atoms found in data file"),
     {"bad.data": "".join(DL[:5])}),
    ("data: Atoms section cut", READ, by_version(r"Incorrect atom format in data file",
                                                 r"Unexpected end of data file"),
     {"bad.data": "".join(DL[:AI + 3])}),
    ("data: Velocities section cut", READ,
     by_version(r"Invalid atom ID in Velocities section of data file",
                r"Unexpected end of data file"),
     {"bad.data": "".join(DL[:VI + 3])}),
    # (2021 reads the Velocities header as the 9th atom's line)
    ("data: more atoms announced", READ, by_version(r"Incorrect atom format in data file",
                                                    r"Did not assign all atoms correctly"),
     {"bad.data": DATA.replace("8 atoms", "9 atoms")}),
    ("data: atom count not a number", READ, r"Unknown identifier in data file: x atoms",
     {"bad.data": DATA.replace("8 atoms", "x atoms")}),
    ("data: no Masses header", READ, r"Unknown identifier in data file",
     {"bad.data": DATA.replace("Masses\n", "")}),
    ("data: x = nan", READ, r"Expected floating point parameter instead of 'nan'",
     {"bad.data": data_line(AI, 4, "nan")}),
    ("data: x0 text", READ, r"Expected floating point parameter instead of 'abc'",
     {"bad.data": data_line(AI, 8, "abc")}),
    ("data: rho = inf", READ, r"Expected floating point parameter instead of 'inf'",
     {"bad.data": data_line(AI, 2, "inf")}),
    ("data: u = nan", READ, r"Expected floating point parameter instead of 'nan'",
     {"bad.data": data_line(AI, 3, "nan")}),
    ("data: rho < 0", READ, r"atom 2 has rho = -2 \(must be > 0\)",
     {"bad.data": data_line(AI + 1, 2, "-2")}),
    ("data: atom type 5", READ, by_version(r"Invalid atom type in Atoms section of data file",
                                           r"Invalid atom type 5 in Atoms section of data file"),
     {"bad.data": data_line(AI, 1, "5")}),
    ("data: duplicate atom ID", READ, r"Duplicate atom IDs exist",
     {"bad.data": data_line(AI + 7, 0, "1")}),
    ("data: velocity text", READ, r"Expected floating point parameter instead of 'v'",
     {"bad.data": data_line(VI, 2, "v")}),
    ("data: velocity columns", READ,
     by_version(r"Incorrect velocity format in data file",
                r"Incorrect format in Velocities section of data file: 1 0\.1 0\.0 0\.0 7"),
     {"bad.data": data_line(VI, 3, "0.0 7")}),
    # ---- restart files
    ("restart: missing file", "units micro\nread_restart nosuch.restart\n",
     r"Cannot open restart file nosuch\.restart", {}),
    # ---- pair_style asph, pair_coeff, material file
    ("pair: no arguments", pbase() + "pair_style asph",
     r"pair_style asph: the shear modulus is not set", {}),
    ("pair: alpha_W inf", pbase() + "pair_style asph shear 1 alpha_W inf",
     pair_not_a_number("inf"), {}),
    ("pair: h_cr nan", pbase() + "pair_style asph shear 1 h_cr nan",
     pair_not_a_number("nan"), {}),
    ("pair: eta_cut < 0", pbase() + "pair_style asph shear 1 eta_cut -1",
     r"pair_style asph: eta_cut = '-1' must be > 0", {}),
    ("pair: eps text", pbase() + "pair_style asph shear 1 eps tiny",
     pair_not_a_number("tiny"), {}),
    ("pair: alpha_Pi text", pbase() + "pair_style asph shear 1 alpha_Pi two",
     pair_not_a_number("two"), {}),
    ("pair: beta_Pi inf", pbase() + "pair_style asph shear 1 beta_Pi inf",
     pair_not_a_number("inf"), {}),
    ("pair: file no value", pbase() + "pair_style asph file",
     r"pair_style asph: keyword file needs a value", {}),
    ("pair: 2d", "dimension 2\n" + pbase().replace("lattice sc", "lattice sq")
     .replace("0 3 0 3 0 3", "0 3 0 3 -0.5 0.5").replace("boundary s s s", "boundary s s p")
     + SHAPE + PAIR + "run 0", r"pair_style asph is 3-d only", {}),
    ("pair: coeff before style", pbase() + "pair_coeff * * 4.5",
     by_version(r"Pair_coeff command before pair_style is defined",
                r"Pair_coeff command without a pair style"), {}),
    ("coeff: cutoff 0", pbase() + "pair_style asph shear 1\npair_coeff 1 1 0",
     r"pair_coeff for pair_style asph: cutoff = '0' must be a number > 0", {}),
    ("coeff: cutoff inf", pbase() + "pair_style asph shear 1\npair_coeff 1 1 inf",
     pair_not_a_number("inf"), {}),
    ("coeff: cutoff nan", pbase() + "pair_style asph shear 1\npair_coeff 1 1 nan",
     pair_not_a_number("nan"), {}),
    ("coeff: I > J", B2 + "pair_style asph shear 1\npair_coeff 2 1 3",
     r"pair_coeff for pair_style asph: no type pair with I <= J in '2 1'", {}),
    ("coeff: type range", B2 + "pair_style asph shear 1\npair_coeff 1*5 1 3",
     r"Numeric index 5 is out of bounds \(1-2\)", {}),
    ("coeff: extra argument", pbase() + "pair_style asph shear 1\npair_coeff 1 1 3 4",
     r"pair_coeff for pair_style asph: expected 'I J cutoff', got 4", {}),
    ("material: UNITS real", MATRUN,
     r"pair_style asph material potential file mat\.asph requires real units but micro "
     r"units are in use",
     {"mat.asph": MAT_HEADER.replace("micro", "real") + MAT}),
    ("material: empty file", MATRUN, r"pair_style asph: material file mat\.asph has no UNITS: tag",
     {"mat.asph": ""}),
    ("material: shear inf", MATRUN,
     # (the two versions' number parsers take 'inf' and '1e400' differently)
     r"pair_style asph: material file mat\.asph: shear = 'inf' is not a "
     + by_version("number", "finite number"),
     {"mat.asph": MAT_HEADER + MAT.replace("shear 4.691e7", "shear inf")}),
    ("material: shear 1e400", MATRUN,
     r"pair_style asph: material file mat\.asph: shear = '1e400' is not a "
     + by_version("finite number", "number"),
     {"mat.asph": MAT_HEADER + MAT.replace("shear 4.691e7", "shear 1e400")}),
    ("material: shear < 0", MATRUN,
     r"pair_style asph: material file mat\.asph: shear = '-1' must be >= 0",
     {"mat.asph": MAT_HEADER + MAT.replace("shear 4.691e7", "shear -1")}),
    ("material: lacks h_cr", MATRUN, r"pair_style asph: material file mat\.asph lacks the entry h_cr",
     {"mat.asph": MAT_HEADER + MAT.replace("h_cr 1.4\n", "")}),
    ("material: a directory", pbase() + "pair_style asph file .",
     r"pair_style asph: material file \. has no UNITS: tag in its first line", {}),
    # ---- fix asph
    ("fix asph: faults value", FIX + "fix int all asph faults maybe",
     r"fix asph: faults = 'maybe' must be error or warn", {}),
    ("fix asph: faults no value", FIX + "fix int all asph faults",
     r"fix asph: keyword faults needs a value", {}),
    ("fix asph: dtcheck value", FIX + "fix int all asph dtcheck 1",
     r"fix asph: dtcheck = '1' must be error or warn", {}),
    ("fix asph: dtcheck no value", FIX + "fix int all asph dtcheck",
     r"fix asph: keyword dtcheck needs a value", {}),
    ("fix asph: G value", FIX + "fix int all asph G frozen",
     r"fix asph: G = 'frozen' must be evolve or fixed", {}),
    ("fix asph: G no value", FIX + "fix int all asph G",
     r"fix asph: keyword G needs a value", {}),
    ("fix asph: dtmax text", FIX + "fix int all asph cfl 0.3 dtmax big",
     r"Expected floating point parameter instead of 'big' in input script or data file.*"
     r"fix_asph\.cpp", {}),
    ("fix asph: dtmax < 0", FIX + "fix int all asph cfl 0.3 dtmax -1",
     r"fix asph: dtmax = '-1' must be a number > 0", {}),
    ("fix asph: cfl inf", FIX + "fix int all asph cfl inf",
     r"Expected floating point parameter instead of 'inf' in input script or data file.*"
     r"fix_asph\.cpp", {}),
    ("fix asph: positional argument", FIX + "fix int all asph 0.3",
     r"fix asph: unknown keyword '0.3'", {}),
    ("fix asph: no such group", FIX + "fix int nogroup asph", r"Could not find fix group ID", {}),
    ("fix asph: empty group", FIX + "group none empty\nfix int none asph\nrun 0",
     r"fix asph int: group none has no atoms", {}),
    ("fix asph: two on one group", FIX + "fix int all asph\nfix two all asph\nrun 0",
     r"fix asph int: 64 atom\(s\) of group all are also time integrated by fix two \(asph", {}),
    ("fix asph: overlaps fix nve", FIX + "region r block INF INF INF INF INF 0.5\n"
     "group low region r\nfix int all asph\nfix n low nve\nrun 0",
     r"fix asph int: 16 atom\(s\) of group all are also time integrated by fix n \(nve, "
     r"group low\), the first has ID 1", {}),
    ("fix asph: dtcheck error", FIX + "fix int all asph dtcheck error\ntimestep 1\nrun 0",
     r"fix asph: timestep 1 at step 0 is larger than the CFL estimate 0\.0333\d* \(C = 0\.3, "
     r"limited by atom \d+; dtcheck error\)", {}),
    # ---- asph_shape
    ("asph_shape: no arguments", pbase() + "asph_shape", r"asph_shape: expected group-ID", {}),
    ("asph_shape: extra positional", pbase() + "asph_shape all 0.2 0.2 0.05 10 25 60 70",
     r"asph_shape: unknown keyword '70'", {}),
    ("asph_shape: G22 = 0 (singular)", pbase() + "asph_shape all 0.2 0 0.2 0 0 0",
     r"asph_shape: G22 = 0 must be > 0", {}),
    # ---- compute asph/atom
    ("compute asph/atom: h_cr nan", pbase() + "compute a all asph/atom h_cr nan",
     r"Expected floating point parameter instead of 'nan' in input script or data file.*"
     r"compute_asph_atom\.cpp", {}),
    ("compute asph/atom: positional", pbase() + "compute a all asph/atom 1.5",
     r"compute asph/atom: unknown keyword '1\.5'", {}),
    # ---- the plugin shim
    ("plugin: list with argument", "plugin list x",
     r"Illegal plugin list command: takes no arguments", {}),
    ("plugin: unload without style", "plugin unload", r"plugin unload: .*cannot be unloaded", {}),
    ("plugin: load two files", "plugin load a.so b.so", r"plugin load a\.so: .*without the PLUGIN", {}),
    # ---- fix tribo/spring, tribo/damp, tribo/contact, compute tribo/friction
    ("spring: no such group", TB + "fix s nogroup tribo/spring 104 0",
     r"Could not find fix group ID", {}),
    ("spring: K nan", TB + "fix s top tribo/spring nan 0",
     not_a_number("nan", "tribo/spring"), {}),
    ("spring: components no value", TB + "fix s top tribo/spring 104 0 components",
     r"fix tribo/spring: keyword components needs a value", {}),
    ("spring: load text", TB + "fix s top tribo/spring 104 0 load heavy",
     not_a_number("heavy", "tribo/spring"), {}),
    ("damp: Vy text", TB + "fix d top tribo/damp 1 0 y 0",
     not_a_number("y", "tribo/damp"), {}),
    ("damp: gamma inf", TB + "fix d top tribo/damp inf 0 0 0",
     not_a_number("inf", "tribo/damp"), {}),
    ("damp: extra positional", TB + "fix d top tribo/damp 1 0 0 0 5",
     r"fix tribo/damp: unknown keyword '5'", {}),
    ("contact: Kz text", TB + "fix c top tribo/contact sub 1 1 z 1",
     not_a_number("z", "tribo/contact"), {}),
    ("contact: Kx inf", TB + "fix c top tribo/contact sub inf 1 1 1",
     not_a_number("inf", "tribo/contact"), {}),
    ("contact: rcut inf", TB + "fix c top tribo/contact sub 1 1 1 inf",
     not_a_number("inf", "tribo/contact"), {}),
    ("contact: extra argument", TB + "fix c top tribo/contact sub 1 1 1 1 2",
     r"fix tribo/contact: expected 5 arguments after the style, got 6", {}),
    ("friction: extra argument", TB + "fix s top tribo/spring 1 0\n"
     "compute f top tribo/friction s c x",
     r"compute tribo/friction: expected 2 arguments after the style, got 3", {}),
    ("friction: no arguments", TB + "compute f top tribo/friction",
     r"compute tribo/friction: expected 2 arguments after the style, got 0", {}),
]

# bad states set through the Python module: (id, Python statements on lmp, regex)
PY_CASES = [
    ("G singular (Python)", "G[3] = [1, 0, 0, 0, 1, 0, 0, 0, 0]",
     r"pair_style asph: atom 4 has G = \(1 0 0 0 1 0 0 0 0\), which is not positive definite"),
    ("G not symmetric (Python)", "G[3] = [1, 0.5, 0, 0, 1, 0, 0, 0, 1]",
     r"pair_style asph: atom 4 has G = \(1 0\.5 0 0 1 0 0 0 1\), which is not symmetric"),
    ("G nan (Python)", "G[3][4] = float('nan')",
     r"pair_style asph: atom 4 has G = \(.*nan.*\), which is not finite"),
    ("G inf (Python)", "G[3][0] = float('inf')",
     r"pair_style asph: atom 4 has G = \(inf.*\), which is not finite"),
    ("rho = -1 (Python)", "lmp.numpy.extract_atom('rho')[3] = -1",
     r"pair_style asph: atom 4 has rho = -1 \(must be > 0\)"),
    ("u = nan (Python)", "lmp.numpy.extract_atom('esph')[3] = float('nan')",
     r"fix asph: u of atom 4 is not finite at step 0 \(start of run\): u = \(nan\)"),
    ("S = inf (Python)", "lmp.numpy.extract_atom('smd_stress')[3][1] = float('inf')",
     r"fix asph: S of atom 4 is not finite at step 0 \(start of run\): S = \(0 inf 0 0 0 0\)"),
    # a structurally valid restart file with a bad value in it
    ("restart with rho = -1", "lmp.numpy.extract_atom('rho')[3] = -1\n"
     "lmp.command('write_restart bad.restart')\nlmp.close()\n"
     "lmp = asphtribo.lammps(cmdargs=['-log', 'none', '-nocite'])\n"
     "lmp.commands_string('read_restart bad.restart\\nfix int all asph\\n')",
     r"pair_style asph: atom 4 has rho = -1 \(must be > 0\)"),
]

# the cases of the style tests, counted here (they run in their own files)
def inline_cases(func):
    return inspect.getsource(func).count("expect_error(")


EXISTING = {
    "physics/test_errors.py CASES": len(PHYSICS_CASES) + 1,     # + test_error_G_not_spd
    "tribo/test_errors.py CASES": len(TRIBO_CASES),
    "shape/test_asph_shape.py ERRORS": len(fshape.ERRORS)
    + inline_cases(fshape.test_requires_box_and_atom_style_asph),
    "shape/test_compute_asph_atom.py ERRORS": len(fcomp.ERRORS)
    + inline_cases(fcomp.test_error_count_and_atom_style),
    "foundation/test_atom_style.py": len(fas.test_malformed_data_lines.pytestmark[0].args[1])
    + inline_cases(fas.test_bad_atom_style_argument)
    + inline_cases(fas.test_truncated_restart_file_is_an_error),
    "foundation/test_loading.py (plugin shim)": inline_cases(fload.test_plugin_shim_errors),
}


@pytest.fixture(scope="module")
def restart_bytes(tmp_path_factory):
    """a good restart file of pair asph + fix asph (made once)"""
    d = tmp_path_factory.mktemp("rst")
    p = run_lmp(GOOD + "timestep 0.001\nrun 2\nwrite_restart good.restart\n", cwd=str(d))
    assert p.returncode == 0, p.out[-2000:]
    return (d / "good.restart").read_bytes()


# not errors from LAMMPS 2022 on (tested: 4 Feb 2025), by LAMMPS' own design
NOT_ERRORS_2022 = {
    "coeff: I > J": "LAMMPS 2022+ swaps I > J before the pair style sees them "
                    "(test_pair_coeff_i_greater_than_j_is_swapped)",
    "plugin: list with argument": "lmp_asph uses LAMMPS' own plugin command (it has PLUGIN)",
    "plugin: unload without style": "lmp_asph uses LAMMPS' own plugin command (it has PLUGIN)",
    "plugin: load two files": "lmp_asph uses LAMMPS' own plugin command (it has PLUGIN)",
}


@pytest.mark.skipif(not NATIVE_PLUGIN_CLEAR, reason="LAMMPS 2021 passes I > J to the style")
def test_pair_coeff_i_greater_than_j_is_swapped():
    # the (1, 2) coefficient is missing without `pair_coeff 2 1`, and set by it
    coeffs = "pair_style asph shear 1\npair_coeff 1 1 3\npair_coeff 2 2 3\n"
    check_clean_error(run_lmp(B2 + SHAPE + coeffs + "run 0 post no\n"),
                      r"pair_style asph: no pair_coeff for atom types 1 2")
    p = run_lmp(B2 + SHAPE + coeffs + "pair_coeff 2 1 3\nrun 0 post no\n")
    assert p.returncode == 0 and "ERROR" not in p.out, p.out[-2000:]


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_bad_input(case, tmp_path):
    name, script, pattern, files = case
    if NATIVE_PLUGIN_CLEAR and name in NOT_ERRORS_2022:
        pytest.skip(NOT_ERRORS_2022[name])
    for fname, text in files.items():
        (tmp_path / fname).write_text(text)
    check_clean_error(run_lmp(script + "\n", cwd=str(tmp_path)), pattern)


@pytest.mark.parametrize("name", list(RESTART_CUTS), ids=list(RESTART_CUTS))
def test_bad_restart_file(name, restart_bytes, tmp_path):
    cut, pattern = RESTART_CUTS[name]
    (tmp_path / "bad.restart").write_bytes(cut(restart_bytes))
    check_clean_error(run_lmp(RESTART, cwd=str(tmp_path)), pattern)


@pytest.mark.parametrize("case", PY_CASES, ids=[c[0] for c in PY_CASES])
def test_bad_state_from_python(case, tmp_path):
    name, stmt, pattern = case
    setup = GOOD.replace("asph_shape all 0.8 0.8 0.8 0 0 0 rho 1.061 u 1.0",
                         "asph_shape all 1 1 1 0 0 0 rho 1.061 u 1.0")
    code = f"""import asphtribo
lmp = asphtribo.lammps(cmdargs=["-log", "none", "-nocite"])
lmp.commands_string('''{setup}''')
G = lmp.numpy.extract_atom("smd_data_9")
{stmt}
lmp.command("run 0")
print("NO ERROR")
"""
    p = run_python(code, cwd=str(tmp_path))
    check_clean_error(p, pattern)


# the number of cases, as doc/guarantees.md gives it (both change together)
TOTAL = 244


def test_count(capsys):
    """the number of bad-input cases: the style tests' and this file's, exactly the
    number that doc/guarantees.md states"""
    new = len(CASES) + len(RESTART_CUTS) + len(PY_CASES)
    total = sum(EXISTING.values()) + new
    # not errors from LAMMPS 2022 on, and skipped there: this file's and the plugin
    # shim's (foundation/test_loading.py skips its whole test: lmp_asph has PLUGIN)
    skipped_2022 = len(NOT_ERRORS_2022) + EXISTING["foundation/test_loading.py (plugin shim)"]
    with capsys.disabled():
        print()
        for k, n in EXISTING.items():
            print(f"  {k}: {n}")
        print(f"  reliability/test_bad_input.py: {new}")
        print(f"bad-input cases: {total}; skipped from LAMMPS 2022 on: {skipped_2022}"
              + (" (this LAMMPS)" if NATIVE_PLUGIN_CLEAR else ""))
    assert len({c[0] for c in CASES}) == len(CASES)
    assert total == TOTAL, f"{total} bad-input cases: update TOTAL and doc/guarantees.md"
    doc = open(os.path.join(os.environ.get("ASPHTRIBO_SOURCE", ""), "doc", "guarantees.md")).read()
    assert re.search(rf"\b{TOTAL} cases\b", doc), f"doc/guarantees.md does not say {TOTAL} cases"
    assert re.search(rf"\b{skipped_2022} of them are not errors in LAMMPS 2022", doc), \
        f"doc/guarantees.md does not say that {skipped_2022} cases are skipped from 2022 on"
