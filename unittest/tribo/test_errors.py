"""Every bad argument and inconsistent set-up of fix tribo/spring, fix tribo/damp,
fix tribo/contact and compute tribo/friction ends in a LAMMPS ERROR that names the
command and the offending value, group or fix ID, with a non-zero exit and no crash.
Debian's LAMMPS aborts on errors, so each case runs in its own lmp_asph process.

Catches: a bad value accepted silently (a default used instead, NaN later, a
division by an empty group's size), a crash instead of a message, and messages
that do not say what is wrong."""

import re

import pytest

from asph_testutil import by_version, expect_error


def not_a_number(text, style):
    """LAMMPS' own message (utils::numeric) for an argument of fix `style` that is not a
    number; the source file in the message names the fix"""
    return (rf"Expected floating point parameter instead of '{re.escape(text)}' in input script "
            rf"or data file.*fix_{style.replace('/', '_')}\.cpp")


def not_finite(what, text, style):
    """a number too large for a double: LAMMPS 2021 reads it as inf (the fix's message),
    LAMMPS 2022+ refuses it in utils::numeric"""
    return by_version(rf"fix {style}: {what} = '{re.escape(text)}' is not a finite number",
                      rf"Floating point number {re.escape(text)} in input script or data file "
                      rf"is out of range")


def base(style="asph"):
    """Two 3x3 layers one spacing apart (type 1 below = `sub`, type 2 = `top`), and an
    empty group `none`."""
    return f"""units micro
atom_style {style}
atom_modify map array
boundary p p f
lattice sc 0.7374
region box block 0 3 0 3 -1 3
create_box 2 box
region r1 block INF INF INF INF -0.1 0.1
region r2 block INF INF INF INF 0.9 1.1
create_atoms 1 region r1
create_atoms 2 region r2
mass * 1.061
group sub type 1
group top type 2
group none empty
pair_style zero 1.5
pair_coeff * *
"""


CON = "fix c top tribo/contact sub 20.8 20.8 20.8 1.0428\n"
SPR = "fix s top tribo/spring 104 50\n"

# (id, input script, regex of the ERROR line)
CASES = [
    # fix tribo/spring
    ("spring: too few", base() + "fix s top tribo/spring 104",
     r"fix tribo/spring: too few arguments; usage: fix ID group tribo/spring K V"),
    ("spring: K text", base() + "fix s top tribo/spring abc 0",
     not_a_number("abc", "tribo/spring")),
    ("spring: K < 0", base() + "fix s top tribo/spring -1 0",
     r"fix tribo/spring: K = -1 must be > 0"),
    ("spring: K = 0", base() + "fix s top tribo/spring 0 0",
     r"fix tribo/spring: K = 0 must be > 0"),
    ("spring: K inf", base() + "fix s top tribo/spring 1e400 0",
     not_finite("K", "1e400", "tribo/spring")),
    ("spring: V text", base() + "fix s top tribo/spring 104 fast",
     not_a_number("fast", "tribo/spring")),
    ("spring: unknown keyword", base() + "fix s top tribo/spring 104 0 push 1",
     r"fix tribo/spring: unknown keyword 'push' \(known: components load\)"),
    ("spring: load no value", base() + "fix s top tribo/spring 104 0 load",
     r"fix tribo/spring: keyword load needs a value"),
    ("spring: load nan", base() + "fix s top tribo/spring 104 0 load nan",
     not_a_number("nan", "tribo/spring")),
    ("spring: components", base() + "fix s top tribo/spring 104 0 components xx",
     r"fix tribo/spring: components = 'xx' must be one of xyz xy xz yz x y z"),
    ("spring: atom style", base("atomic") + "fix s top tribo/spring 104 0",
     r"fix tribo/spring needs the reference positions x0 of atom_style asph, not atom_style "
     r"atomic"),
    ("spring: empty group", base() + "fix s none tribo/spring 104 0 load 10\nrun 0",
     r"fix tribo/spring: group none has no atoms"),
    ("spring: respa", base() + SPR + "run_style respa 2 2\nrun 0",
     r"fix tribo/spring does not support run_style respa"),
    ("spring: reset_timestep", base() + SPR + "reset_timestep 100",
     r"Cannot reset timestep with (a )?time-dependent fix (tribo/spring )?defined"),
    # fix tribo/damp
    ("damp: too few", base() + "fix d top tribo/damp 1000 0 0",
     r"fix tribo/damp: too few arguments; usage: fix ID group tribo/damp gamma Vx Vy Vz"),
    ("damp: gamma text", base() + "fix d top tribo/damp g 0 0 0",
     not_a_number("g", "tribo/damp")),
    ("damp: gamma < 0", base() + "fix d top tribo/damp -5 0 0 0",
     r"fix tribo/damp: gamma = -5 must be > 0"),
    ("damp: gamma = 0", base() + "fix d top tribo/damp 0 0 0 0",
     r"fix tribo/damp: gamma = 0 must be > 0"),
    ("damp: Vz text", base() + "fix d top tribo/damp 1000 50 0 up",
     not_a_number("up", "tribo/damp")),
    ("damp: Vx inf", base() + "fix d top tribo/damp 1000 inf 0 0",
     not_a_number("inf", "tribo/damp")),
    ("damp: unknown keyword", base() + "fix d top tribo/damp 1000 0 0 0 mode exact",
     r"fix tribo/damp: unknown keyword 'mode' \(known: integrate components\)"),
    ("damp: integrate no value", base() + "fix d top tribo/damp 1000 0 0 0 integrate",
     r"fix tribo/damp: keyword integrate needs a value"),
    ("damp: integrate value", base() + "fix d top tribo/damp 1000 0 0 0 integrate verlet",
     r"fix tribo/damp: integrate = 'verlet' must be exact or force"),
    ("damp: components value", base() + "fix d top tribo/damp 1000 0 0 0 components w",
     r"fix tribo/damp: components = 'w' must be one of xyz xy xz yz x y z"),
    ("damp: components no value", base() + "fix d top tribo/damp 1000 0 0 0 components",
     r"fix tribo/damp: keyword components needs a value"),
    ("damp: force unstable", base() + "fix d top tribo/damp 1000 0 0 0 integrate force\n"
     "timestep 0.01\nrun 0",
     r"fix tribo/damp integrate force: gamma\*dt = 10 >= 2 is unstable.*use integrate exact "
     r"or a time step < 0.002"),
    ("damp: respa", base() + "fix d top tribo/damp 10 0 0 0\n"
     "run_style respa 2 2\nrun 0",
     r"fix tribo/damp does not support run_style respa"),
    # fix tribo/contact
    ("contact: arg count", base() + "fix c top tribo/contact sub 20.8 20.8 1.0428",
     r"fix tribo/contact: expected 5 arguments after the style, got 4; usage: fix ID group "
     r"tribo/contact group2-ID Kx Ky Kz rcut"),
    ("contact: no group2", base() + "fix c top tribo/contact floor 1 1 1 1",
     r"fix tribo/contact: group2 'floor' does not exist"),
    ("contact: Ky < 0", base() + "fix c top tribo/contact sub 1 -2 1 1",
     r"fix tribo/contact: Ky = -2 must be >= 0"),
    ("contact: Kx text", base() + "fix c top tribo/contact sub stiff 1 1 1",
     not_a_number("stiff", "tribo/contact")),
    ("contact: K all 0", base() + "fix c top tribo/contact sub 0 0 0 1",
     r"fix tribo/contact: Kx, Ky, Kz are all 0"),
    ("contact: rcut = 0", base() + "fix c top tribo/contact sub 1 1 1 0",
     r"fix tribo/contact: rcut = 0 must be > 0"),
    ("contact: rcut < 0", base() + "fix c top tribo/contact sub 1 1 1 -1",
     r"fix tribo/contact: rcut = -1 must be > 0"),
    ("contact: rcut text", base() + "fix c top tribo/contact sub 1 1 1 far",
     not_a_number("far", "tribo/contact")),
    ("contact: group empty", base() + "fix c none tribo/contact sub 1 1 1 1\nrun 0",
     r"fix tribo/contact: group none has no atoms"),
    ("contact: group2 empty", base() + "fix c top tribo/contact none 1 1 1 1\nrun 0",
     r"fix tribo/contact: group2 none has no atoms"),
    ("contact: overlap", base() + "group both union top sub\n"
     "fix c both tribo/contact sub 1 1 1 1\nrun 0",
     r"fix tribo/contact: groups both and sub overlap: 9 atoms are in both \(the first has "
     r"ID 1\)"),
    ("contact: same group", base() + "fix c top tribo/contact top 1 1 1 1\nrun 0",
     r"fix tribo/contact: groups top and top overlap: 9 atoms are in both"),
    ("contact: group2 deleted", base() + CON + "group sub delete\nrun 0",
     r"fix tribo/contact: group2 'sub' does not exist"),
    ("contact: ghost cutoff", base().replace("pair_style zero 1.5", "pair_style zero 0.5") + CON
     + "run 0",
     r"fix tribo/contact: rcut \+ skin = 1.1428 exceeds the ghost-atom cutoff 0.6 .*use "
     r"comm_modify cutoff 1.1428 or more"),
    ("contact: coincident atoms", base() + CON + "set atom 10 x 0 y 0 z 0\nrun 0",
     r"fix tribo/contact: atoms 1 and 10 are at the same position at step 0"),
    ("contact: respa", base() + CON + "run_style respa 2 2\nrun 0",
     r"fix tribo/contact does not support run_style respa"),
    # compute tribo/friction
    ("friction: arg count", base() + SPR + "compute f top tribo/friction s",
     r"compute tribo/friction: expected 2 arguments after the style, got 1; usage: compute ID "
     r"group tribo/friction spring-fix-ID contact-fix-ID"),
    ("friction: no spring fix", base() + CON + "compute f top tribo/friction nosuch c",
     r"compute tribo/friction: spring fix ID 'nosuch' does not exist"),
    ("friction: no contact fix", base() + SPR + "compute f top tribo/friction s nosuch",
     r"compute tribo/friction: contact fix ID 'nosuch' does not exist"),
    ("friction: spring wrong style", base() + CON + "fix n top nve\n"
     "compute f top tribo/friction n c",
     r"compute tribo/friction: spring fix 'n' is fix nve, not fix tribo/spring"),
    ("friction: contact wrong style", base() + SPR + CON + "compute f top tribo/friction s s",
     r"compute tribo/friction: contact fix 's' is fix tribo/spring, not fix tribo/contact"),
    ("friction: fix removed", base() + SPR + CON + "compute f top tribo/friction s c\n"
     "unfix s\nthermo_style custom step c_f[3]\nrun 0",
     r"compute tribo/friction: spring fix ID 's' does not exist"),
]


@pytest.mark.parametrize("name, script, pattern", CASES, ids=[c[0] for c in CASES])
def test_error(name, script, pattern):
    expect_error(script, pattern)


def test_count():
    """The number of error cases, for the bad-input suite's tally."""
    print(f"tribo error cases: {len(CASES)}")
    assert len(CASES) == 49
