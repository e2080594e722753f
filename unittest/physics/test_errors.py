"""Every bad argument of pair_style asph, pair_coeff (asph), the material file and
fix asph, and every bad state they check at setup or during a run, ends in a
LAMMPS ERROR that names the command, the keyword or quantity and the value.
Debian's LAMMPS aborts on errors, so each case runs in its own process.

Catches: a bad value accepted silently (a default used instead, or a crash later),
and messages that do not say what is wrong."""

import os
import re

import pytest

from asph_testutil import by_version, expect_error, run_python

POT = os.path.join(os.environ.get("ASPHTRIBO_SOURCE", ""), "potentials", "SiO2_alpha.asph")


def not_a_number(text, kind="floating point"):
    """LAMMPS' own message (utils::numeric, inumeric) for an argument of pair_style asph
    or pair_coeff that is not a number; the source file in the message names the style"""
    return (rf"Expected {kind} parameter instead of '{re.escape(text)}' in input script or "
            rf"data file.*pair_asph\.cpp")


def not_finite(what, text):
    """a number too large for a double: LAMMPS 2021 reads it as inf (the style's message),
    LAMMPS 2022+ refuses it in utils::numeric"""
    return by_version(rf"{what} = '{re.escape(text)}' is not a finite number",
                      rf"Floating point number {re.escape(text)} in input script or data file "
                      rf"is out of range")


def base(units="micro", style="asph", ntypes=1, vel=True):
    return f"""units {units}
atom_style {style}
atom_modify map array
boundary s s s
{"comm_modify vel yes" if vel else ""}
lattice sc 1.0
region box block 0 3 0 3 0 3
create_box {ntypes} box
create_atoms 1 box
mass * 1.061
"""


SHAPE = "asph_shape all 0.8 0.8 0.8 0 0 0 rho 1.061 u 1.0\n"
PAIR = "pair_style asph shear 100\npair_coeff * * 4.5\n"
GOOD = base() + SHAPE + PAIR + "fix int all asph\n"

HEADER = "# DATE: 2026-12-13 UNITS: micro CONTRIBUTOR: ASPH-TRIBO developers\n"
FULL = "alpha_W 0.1\nh_cr 1.4\nalpha_Pi 2\nbeta_Pi 5\neps 0.01\nshear 4.691e7\n"

# (id, script, regex of the ERROR line, material file text or None)
CASES = [
    # pair_style asph keywords
    ("alpha_W<0", base() + "pair_style asph shear 1 alpha_W -1",
     r"pair_style asph: alpha_W = '-1' must be > 0", None),
    ("alpha_W nan", base() + "pair_style asph shear 1 alpha_W abc",
     not_a_number("abc"), None),
    ("h_cr<1", base() + "pair_style asph shear 1 h_cr 0.5",
     r"pair_style asph: h_cr = '0.5' must be >= 1", None),
    ("alpha_Pi<0", base() + "pair_style asph shear 1 alpha_Pi -1",
     r"pair_style asph: alpha_Pi = '-1' must be >= 0", None),
    ("beta_Pi<0", base() + "pair_style asph shear 1 beta_Pi -2",
     r"pair_style asph: beta_Pi = '-2' must be >= 0", None),
    ("eps=0", base() + "pair_style asph shear 1 eps 0",
     r"pair_style asph: eps = '0' must be > 0", None),
    ("shear<0", base() + "pair_style asph shear -5",
     r"pair_style asph: shear = '-5' must be >= 0", None),
    ("shear nan", base() + "pair_style asph shear 1e400",
     not_finite("pair_style asph: shear", "1e400"), None),
    ("eta_cut=0", base() + "pair_style asph shear 1 eta_cut 0",
     r"pair_style asph: eta_cut = '0' must be > 0", None),
    ("unknown keyword", base() + "pair_style asph shear 1 foo 1",
     r"pair_style asph: unknown keyword 'foo'", None),
    ("visc form", base() + "pair_style asph shear 1 visc strange",
     r"pair_style asph: visc = 'strange' must be dissipative or paper", None),
    ("visc no value", base() + "pair_style asph shear 1 visc",
     r"pair_style asph: keyword visc needs a value", None),
    ("missing value", base() + "pair_style asph eps 0.1 shear",
     r"pair_style asph: keyword shear needs a value", None),
    ("no shear", base() + "pair_style asph alpha_W 0.1",
     r"pair_style asph: the shear modulus is not set", None),
    ("file twice", base() + f"pair_style asph file {POT} file {POT}",
     r"pair_style asph: keyword file given twice", None),
    ("isa unknown", base() + "pair_style asph shear 1 isa sse9",
     r"pair_style asph: isa = 'sse9' must be auto, avx512, avx2 or baseline", None),
    ("isa no value", base() + "pair_style asph shear 1 isa",
     r"pair_style asph: keyword isa needs a value", None),
    ("threads 0", base() + "pair_style asph shear 1 threads 0",
     r"pair_style asph: threads = '0' must be an integer >= 1", None),
    ("threads text", base() + "pair_style asph shear 1 threads two",
     not_a_number("two", "integer"), None),
    ("threads fraction", base() + "pair_style asph shear 1 threads 1.5",
     not_a_number("1.5", "integer"), None),
    # the material file
    ("file missing", base() + "pair_style asph file no_such.asph",
     r"pair_style asph: cannot open material file no_such\.asph", None),
    ("file units", base("metal") + f"pair_style asph file {POT}",
     r"pair_style asph material.*requires micro units but metal units", None),
    ("file no UNITS", base() + "pair_style asph file mat.asph",
     r"pair_style asph: material file mat\.asph has no UNITS: tag", "# DATE: 2026\n" + FULL),
    ("file lacks shear", base() + "pair_style asph file mat.asph",
     r"pair_style asph: material file mat\.asph lacks the entry shear",
     HEADER + FULL.replace("shear 4.691e7\n", "")),
    ("file unknown entry", base() + "pair_style asph file mat.asph",
     r"pair_style asph: material file mat\.asph: unknown entry 'youngs'",
     HEADER + FULL + "youngs 3\n"),
    ("file bad value", base() + "pair_style asph file mat.asph",
     r"pair_style asph: material file mat\.asph: eps = 'small' is not a number",
     HEADER + FULL.replace("eps 0.01", "eps small")),
    ("file bad range", base() + "pair_style asph file mat.asph",
     r"pair_style asph: material file mat\.asph: h_cr = '0.9' must be >= 1",
     HEADER + FULL.replace("h_cr 1.4", "h_cr 0.9")),
    ("file no value", base() + "pair_style asph file mat.asph",
     r"pair_style asph: material file mat\.asph: entry beta_Pi has no value",
     HEADER + FULL.replace("beta_Pi 5", "beta_Pi")),
    ("file two values", base() + "pair_style asph file mat.asph",
     r"pair_style asph: material file mat\.asph: entry beta_Pi has more than one value",
     HEADER + FULL.replace("beta_Pi 5", "beta_Pi 5 6")),
    ("file duplicate", base() + "pair_style asph file mat.asph",
     r"pair_style asph: material file mat\.asph: eps given twice", HEADER + FULL + "eps 1\n"),
    # pair_coeff
    ("coeff nargs", base() + "pair_style asph shear 1\npair_coeff 1 1",
     r"pair_coeff for pair_style asph: expected 'I J cutoff', got 2", None),
    ("coeff type", base() + "pair_style asph shear 1\npair_coeff 1 2 4.0",
     r"Numeric index 2 is out of bounds \(1-1\)", None),
    ("coeff type text", base() + "pair_style asph shear 1\npair_coeff a 1 4.0",
     r"Invalid range string: a", None),
    ("coeff cutoff<0", base() + "pair_style asph shear 1\npair_coeff 1 1 -3",
     r"pair_coeff for pair_style asph: cutoff = '-3' must be a number > 0", None),
    ("coeff cutoff text", base() + "pair_style asph shear 1\npair_coeff 1 1 far",
     not_a_number("far"), None),
    # checks at run setup
    ("atom style", base(style="atomic") + "pair_style asph shear 1\npair_coeff 1 1 3\nrun 0",
     r"pair_style asph requires atom_style asph \(not atomic\)", None),
    ("ghost velocity", base(vel=False) + SHAPE + PAIR + "run 0",
     r"pair_style asph requires ghost velocities: use comm_modify vel yes", None),
    ("units", base("metal") + SHAPE + PAIR + "run 0",
     r"pair_style asph needs units in which force = mass .* not units metal", None),
    ("cross pair", base(ntypes=2) + SHAPE + "pair_style asph shear 1\npair_coeff 1 1 4\n"
     "pair_coeff 2 2 4\nrun 0", r"pair_style asph: no pair_coeff for atom types 1 2", None),
    ("rho unset", base() + PAIR + "run 0", r"pair_style asph: atom \d+ has rho = 0", None),
    ("G unset", base() + "set group all sph/rho 1.061\n" + PAIR + "run 0",
     r"pair_style asph: atom \d+ has no kernel tensor G", None),
    # fix asph
    ("fix cfl<0", GOOD.replace("fix int all asph", "fix int all asph cfl -1"),
     r"fix asph: cfl = '-1' must be a number > 0", None),
    ("fix cfl text", GOOD.replace("fix int all asph", "fix int all asph cfl fast"),
     r"Expected floating point parameter instead of 'fast' in input script or data file.*"
     r"fix_asph\.cpp", None),
    ("fix cfl no value", GOOD.replace("fix int all asph", "fix int all asph cfl"),
     r"fix asph: keyword cfl needs a value", None),
    ("fix keyword", GOOD.replace("fix int all asph", "fix int all asph foo 1"),
     r"fix asph: unknown keyword 'foo'", None),
    ("fix dtmax alone", GOOD.replace("fix int all asph", "fix int all asph dtmax 0.1"),
     r"fix asph: keyword dtmax needs keyword cfl", None),
    ("fix dtmax=0", GOOD.replace("fix int all asph", "fix int all asph cfl 0.3 dtmax 0"),
     r"fix asph: dtmax = '0' must be a number > 0", None),
    ("fix atom style", base(style="atomic") + "fix int all asph",
     r"fix asph requires atom_style asph \(not atomic\)", None),
    ("fix no pair", base() + SHAPE + "pair_style zero 3.0\npair_coeff * *\n"
     "fix int all asph\nrun 0", r"fix asph requires pair_style asph", None),
    ("fix two instances", base() + SHAPE + "pair_style hybrid/overlay asph shear 1 asph shear 2\n"
     "pair_coeff 1 1 asph 1 4.5\npair_coeff 1 1 asph 2 4.5\nfix int all asph\nrun 0",
     r"fix asph: atom type 1 has pair_coeff in two pair_style asph instances", None),
    # G leaves SPD during a run: expansion v_z = 10 z with far too large a step
    ("G not SPD in run", GOOD + "variable vz atom 10*z\nvelocity all set 0 0 v_vz\n"
     "timestep 0.5\nrun 1",
     r"fix asph: G of atom \d+ is not positive definite at step 1 \(full-step estimate\): "
     r"G = \(0\.8 .*-0\.0", None),
]


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_error(case, tmp_path):
    name, script, pattern, material = case
    if material is not None:
        (tmp_path / "mat.asph").write_text(material)
    expect_error(script + "\n", pattern, cwd=str(tmp_path))


def test_error_count():
    """the list above covers every keyword of the three commands"""
    print(f"{len(CASES) + 1} error cases")
    text = " ".join(c[1] for c in CASES)
    for key in ["alpha_W", "h_cr", "alpha_Pi", "beta_Pi", "eps", "shear", "eta_cut", "file", "visc",
                "isa", "threads", "cfl", "dtmax"]:
        assert key in text
    assert len(CASES) >= 40


# G set but not SPD (data files cannot carry G; set it through the Python module)
def test_error_G_not_spd(tmp_path):
    code = f"""
import asphtribo
lmp = asphtribo.lammps(cmdargs=["-log", "none", "-nocite"])
lmp.commands_string('''{GOOD}''')
G = lmp.numpy.extract_atom("smd_data_9")
G[3] = [1, 0, 0, 0, 1, 0, 0, 0, -1]
lmp.command("run 0")
"""
    p = run_python(code, cwd=str(tmp_path))
    assert p.returncode != 0
    assert re.search(r"ERROR.*pair_style asph: atom \d+ has G = \(1 0 0 0 1 0 0 0 -1\), "
                     r"which is not positive definite", p.out), p.out[-2000:]
