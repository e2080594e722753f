"""The kernel's reach against the pair cutoff during a run (pair_style asph reach).

A free block (G = 0.5/um: reach eta_cut/lambda_min(G) = 6.857 um, cutoff 7.0) expands
at 1/us: G shrinks and the reach passes the cutoff near step 36. pair_style asph
compares the largest reach with each cutoff at every re-neighbouring: the first time
in a run that it is past the cutoff (and past the reach the run started with), a
warning names the step, the atom, the reach and the cutoff, once per run; with
`reach error` the run stops there. The reach printed is the one compute asph/atom
gives at that step (its largest semi-axis times eta_cut).

Catches: a kernel that grows past the cutoff without a message (the old check ran at
the first step of a run only), a message every step, a reach that is not the atoms'."""

import re

import pytest

from asph_testutil import expect_error, run_lmp

ETA_CUT = (__import__("math").log(1e6) / 0.1) ** 0.25    # the default, doc/pair_asph.md

BLOCK = """units micro
atom_style asph
atom_modify map array
boundary s s s
comm_modify vel yes
lattice sc 1.0
region box block 0 6 0 6 0 6
create_box 1 box
create_atoms 1 box
mass 1 1.061
asph_shape all 0.5 0.5 0.5 0 0 0 rho 1.061 u 0
pair_style asph shear 100 {reach}
pair_coeff 1 1 {cut}
velocity all ramp vx -2.5 2.5 x 0 5 units box
velocity all ramp vy -2.5 2.5 y 0 5 units box sum yes
velocity all ramp vz -2.5 2.5 z 0 5 units box sum yes
neigh_modify every 1 delay 0 check {check}
fix int all asph
compute g all asph/atom
compute m all reduce max c_g[20]
thermo_style custom step c_m
thermo 1
thermo_modify format float %.10g
timestep 0.001
run 60
run {run2}
"""
WARN = re.compile(r"pair_style asph: at step (\d+) the kernel of atom (\d+) \(type 1\) reaches "
                  r"eta_cut/lambda_min\(G\) = (\S+), past the pair_coeff 1 1 cutoff (\S+) "
                  r"\(largest reach at the start of the run: (\S+)\)")


def thermo(out):
    """step -> largest semi-axis, from the thermo rows"""
    rows = {}
    for line in out.splitlines():
        f = line.split()
        if len(f) == 2 and f[0].isdigit():
            rows[int(f[0])] = float(f[1])
    return rows


def run(cut=7.0, reach="", check="no", run2=20, np_=1):
    p = run_lmp(BLOCK.format(cut=cut, reach=reach, check=check, run2=run2), np=np_)
    assert p.returncode == 0, p.out[-3000:]
    return p, thermo(p.out), [m.groups() for m in WARN.finditer(p.out)]


@pytest.fixture(scope="module")
def one_rank():
    return run()


def test_warned_once_per_run_with_the_reach(one_rank):
    p, semi, warned = one_rank
    assert len(warned) == 2, p.out[-3000:]    # run 60, then run 20: once in each
    (s1, a1, r1, c1, start1), (s2, a2, r2, c2, start2) = warned
    s1, s2 = int(s1), int(s2)
    assert float(c1) == 7.0 and float(start1) == pytest.approx(ETA_CUT / 0.5, rel=1e-5)
    # re-neighbouring every step: the first step whose kernel is past the cutoff
    # (pair compute sees the full-step estimate of G, thermo the end of the step)
    assert ETA_CUT * semi[s1 - 2] < 7.0 < float(r1)
    assert float(r1) == pytest.approx(ETA_CUT * semi[s1], rel=2e-3)
    assert s1 == min(s for s, v in semi.items() if ETA_CUT * v > 7.0) + 1 or \
        s1 == min(s for s, v in semi.items() if ETA_CUT * v > 7.0)
    # the second run starts past the cutoff (the run-start warning) and warns as soon
    # as the kernel grows past its own start
    assert "cutoff 7 is smaller than the largest kernel semi-axis" in p.out
    assert float(start2) == pytest.approx(ETA_CUT * semi[60], rel=1e-5)
    assert 60 < s2 <= 62 and float(r2) > float(start2)


def test_reneighbouring_on_demand():
    """with LAMMPS' default neigh_modify check: at the first re-neighbouring after the
    crossing, a few steps later at most"""
    p, semi, warned = run(check="yes", run2=0)
    assert len(warned) == 1, p.out[-3000:]
    step = int(warned[0][0])
    first = min(s for s, v in semi.items() if ETA_CUT * v > 7.0)
    assert first - 1 <= step <= first + 10, (step, first)
    assert float(warned[0][2]) > 7.0


def test_two_ranks_same_message(one_rank):
    _, _, warned1 = one_rank
    assert len(warned1) == 2
    p, _, warned2 = run(np_=2)
    assert warned2 == warned1, (warned1, warned2)


def test_wide_cutoff_silent():
    p, semi, warned = run(cut=8.0, run2=0)
    assert warned == [] and "WARNING: pair_style asph" not in p.out, p.out[-3000:]
    assert ETA_CUT * max(semi.values()) > 7.05    # the kernel did grow past 7


def test_reach_error():
    line = expect_error(BLOCK.format(cut=7.0, reach="reach error", check="no", run2=0),
                        r"pair_style asph: at step \d+ the kernel of atom \d+ \(type 1\) reaches "
                        r"eta_cut/lambda_min\(G\) = \S+, past the pair_coeff 1 1 cutoff 7 .*"
                        r"\(reach error\)")
    assert "ERROR" in line


def test_reach_bad_value():
    expect_error(BLOCK.format(cut=7.0, reach="reach maybe", check="no", run2=0),
                 r"pair_style asph: reach = 'maybe' must be warn or error")
