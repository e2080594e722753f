"""pair_style asph ... precision mixed: the per-pair arithmetic in float, every sum in
double (pair_asph_loop.h). Close to double (float round-off, not more), momentum
still conserved pair by pair, restart continuation exact, the keyword checked, the
choice reported. The physics tests of laws run in both precisions themselves (their
`prec` parameter); bench/precision.py sets them side by side, with the tests that
compare runs to 1e-10, which differ at float round-off (doc/performance.md). Mixed on
2 ranks, newton on and off, against 1 rank and double: test_mixed_on_2_ranks."""

import os

import numpy as np
import pytest

from asph_testutil import ISAS, expect_error, run_lmp
from test_parallel import DRIVER, FIELDS, load, script_head, write_block
from asph_testutil import run_python


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    d = str(tmp_path_factory.mktemp("precision"))
    write_block(d)
    return d


def trajectory(d, prec, name, steps=20, np_=1, newton="on"):
    head = script_head(newton, pair=f"pair_style asph shear 100 precision {prec}\npair_coeff 1 1 5.0")
    body = f"lmp.commands_string({head!r})\nset_GS()\nlmp.command('run 0')\n" \
           f"save('start_' + {name!r})\nlmp.command('run {steps}')\nsave({name!r})"
    p = run_python(DRIVER % {"fields": FIELDS, "body": body}, np=np_, cwd=d)
    assert p.returncode == 0, p.out[-3000:]
    return load(d, name) | {"start": load(d, "start_" + name)}


# Catches: a mixed loop that is not float at all (no difference), one with an error
# beyond float round-off (a wrong constant or field in float), and a change of the
# double results by the option.
def test_mixed_close_to_double(workdir):
    dbl = trajectory(workdir, "double", "double.json")
    mix = trajectory(workdir, "mixed", "mixed.json")
    for f, _, _ in FIELDS:
        change = np.abs(dbl[f] - dbl["start"][f]).max()
        diff = np.abs(mix[f] - dbl[f]).max()
        print(f"{f}: mixed - double {diff:.3g}, change over the run {change:.3g}")
        assert diff < 1e-5 * change, f
    assert np.abs(mix["v"] - dbl["v"]).max() > 0.0    # float is used
    assert abs(mix["pv"] - dbl["pv"]) < 1e-6 * abs(dbl["pv"])


# Catches: pair forces that are no longer equal and opposite in float (i and j
# rounding their shares differently), 1e-7 of the forces per step.
def test_mixed_conserves_momentum(workdir):
    mix = trajectory(workdir, "mixed", "mom.json", steps=50)
    p0, p1 = mix["start"]["v"].sum(0), mix["v"].sum(0)    # equal masses
    scale = np.abs(mix["v"]).sum()
    print(f"momentum drift after 50 steps: {np.abs(p1 - p0).max() / scale:.3g} of sum |v|")
    assert np.abs(p1 - p0).max() < 1e-14 * scale


# Catches: a mixed loop whose ghost side is wrong on several ranks (the float copy of
# the cluster blocks not made for ghosts, or made before their G, S, vest arrive), the
# j side of a pair dropped or doubled with newton off or on, and a reverse
# communication of L missing in mixed. On 1 and 2 ranks mixed differs from double by
# float round-off of the pair terms, and from itself by float round-off of another
# order of the pairs; momentum stays conserved with newton on (each pair once, equal
# and opposite) and, with newton off, to float round-off of the forces (a pair across
# ranks is evaluated on both, each side in its own float arithmetic).
@pytest.mark.parametrize("newton", ["on", "off"])
def test_mixed_on_2_ranks(workdir, newton):
    dbl = trajectory(workdir, "double", "double1.json")
    mix1 = trajectory(workdir, "mixed", "mixed1.json")
    mix2 = trajectory(workdir, "mixed", f"mixed2_{newton}.json", np_=2, newton=newton)
    for f, _, _ in FIELDS:
        change = np.abs(dbl[f] - dbl["start"][f]).max()
        d1 = np.abs(mix2[f] - mix1[f]).max()
        dd = np.abs(mix2[f] - dbl[f]).max()
        print(f"newton {newton} {f}: mixed 2 ranks - mixed 1 rank {d1:.3g}, - double {dd:.3g},"
              f" change over the run {change:.3g}")
        assert dd < 1e-5 * change and d1 < 1e-6 * change, f
    assert abs(mix2["pv"] - dbl["pv"]) < 1e-6 * abs(dbl["pv"])
    p0, p1 = mix2["start"]["v"].sum(0), mix2["v"].sum(0)    # equal masses
    drift = np.abs(p1 - p0).max() / np.abs(mix2["v"]).sum()
    print(f"newton {newton}: momentum drift on 2 ranks in mixed after 20 steps: {drift:.3g}")
    assert drift < (1e-14 if newton == "on" else 1e-9)


# Catches: precision not carried by the restart file (the continued run would be
# double), or the float blocks not set up after read_restart.
def test_mixed_restart_continues_exactly(workdir):
    head = script_head(pair="pair_style asph shear 100 precision mixed\npair_coeff 1 1 5.0")
    a = f"""lmp.commands_string({head!r})
set_GS()
lmp.command("run 10")
lmp.command("write_restart rm.bin")
lmp.command("run 10")
save("rm_a.json")"""
    b = """lmp.commands_string('''units micro
atom_style asph
read_restart rm.bin
fix int all asph''')
lmp.command("run 10")
save("rm_b.json")"""
    for code in (a, b):
        p = run_python(DRIVER % {"fields": FIELDS, "body": code}, cwd=workdir)
        assert p.returncode == 0, p.out[-3000:]
    ra, rb = load(workdir, "rm_a.json"), load(workdir, "rm_b.json")
    for f, _, _ in FIELDS:
        assert np.array_equal(ra[f], rb[f]), f


BLOCK = """units micro
atom_style asph
comm_modify vel yes
lattice sc 1.0
region b block 0 4 0 4 0 4
create_box 1 b
create_atoms 1 region b
mass 1 1.061
asph_shape all 0.8 0.8 0.8 0 0 0 rho 1.061 u 10
"""


# Catches: a precision value that is silently taken as double, and a log that does not
# say which loop and precision ran.
def test_keyword_checked_and_reported(tmp_path):
    expect_error(BLOCK + "pair_style asph shear 100 precision single\n",
                 r"pair_style asph: precision = 'single' must be double or mixed",
                 cwd=str(tmp_path))
    for prec in ("double", "mixed"):
        p = run_lmp(BLOCK + f"pair_style asph shear 100 precision {prec}\n"
                    "pair_coeff 1 1 3.0\nfix int all asph\ntimestep 0.001\nrun 1\n",
                    cwd=str(tmp_path))
        assert p.returncode == 0, p.out[-2000:]
        assert f"precision {prec}" in p.out


# Catches: the environment variables that set precision and the vector loop in earlier
# versions still doing so (a setting that the input does not show), or ignored without
# a word. They are read no more: keywords only, and a warning says so.
def test_old_environment_variables_change_nothing(tmp_path):
    p = run_lmp(BLOCK + "pair_style asph shear 100\npair_coeff 1 1 3.0\nfix int all asph\n"
                "timestep 0.001\nrun 1\n", cwd=str(tmp_path),
                env={"ASPHTRIBO_PRECISION": "mixed", "ASPHTRIBO_ISA": "baseline"})
    assert p.returncode == 0, p.out[-2000:]
    assert f"vector loop: {ISAS[0]}, precision double" in p.out, p.out[-2000:]
    for name, key in (("ASPHTRIBO_PRECISION", "precision"), ("ASPHTRIBO_ISA", "isa")):
        assert f"WARNING: pair_style asph: the environment variable {name} is not read (it is " \
               f"ignored): use the keyword {key} of pair_style asph" in p.out, p.out[-2000:]
    # and no warning without them
    p = run_lmp(BLOCK + "pair_style asph shear 100\npair_coeff 1 1 3.0\nrun 0\n",
                cwd=str(tmp_path))
    assert "environment variable" not in p.out, p.out[-2000:]
