"""The three ways of loading ASPH-TRIBO, each before and after `clear`:
plugin load in a LAMMPS with PLUGIN, the drop-in lmp_asph, and Python."""

import os
import re
import shutil

import pytest

from asph_testutil import (LMP_ASPH, PLUGIN, PLUGIN_HOST_LMP, block_script, expect_error,
                           new_lammps, run_lmp, run_python)

# one asph system, run, `clear`, a second one: only works if the styles survive clear
RUN = block_script(n=3) + """
pair_style zero 1.5
pair_coeff * *
velocity all set 0.1 0.0 0.0
fix 1 all nve
run 5
print "natoms=$(atoms)"
"""
SCRIPT = f"plugin load {PLUGIN}\n" + RUN + "clear\n" + RUN

LOOP = f"""plugin load {PLUGIN}
variable a loop 3
label top
clear
{RUN}
next a
jump SELF top
"""


def check_two_runs(p, n=2):
    assert p.returncode == 0, p.out[-3000:]
    assert p.out.count("natoms=27") == n, p.out[-3000:]
    assert "ERROR" not in p.out


def test_lmp_asph_before_and_after_clear():
    p = run_lmp(SCRIPT)
    check_two_runs(p)
    assert "ASPH-TRIBO" in p.out and "present already" in p.out


def test_lmp_asph_parameter_loop_with_clear():
    check_two_runs(run_lmp(LOOP), n=3)


def test_lmp_asph_has_same_command_line_as_lmp():
    # -var and -echo as with lmp; styles listed in -h
    p = run_lmp('print "v=${v}"\n', args=("-var", "v", "42", "-echo", "screen"))
    assert p.returncode == 0 and "v=42" in p.out and 'print "v=${v}"' in p.out


@pytest.mark.skipif(not PLUGIN_HOST_LMP or not os.path.exists(PLUGIN_HOST_LMP),
                    reason="no LAMMPS with PLUGIN was built (ASPHTRIBO_PLUGIN_HOST=OFF)")
class TestPluginLoad:
    def test_before_and_after_clear(self):
        p = run_lmp(SCRIPT, exe=PLUGIN_HOST_LMP)
        check_two_runs(p)
        assert "ASPH-TRIBO" in p.out and "(plugin)" in p.out

    def test_parameter_loop_with_clear(self):
        check_two_runs(run_lmp(LOOP, exe=PLUGIN_HOST_LMP), n=3)

    def test_without_plugin_load_the_style_is_unknown(self):
        # the host really lacks the styles: the tests above are not vacuous
        expect_error(RUN, r"Unrecognized atom style 'asph'", exe=PLUGIN_HOST_LMP)

    def test_plugin_on_two_ranks(self):
        p = run_lmp(SCRIPT, exe=PLUGIN_HOST_LMP, np=2)
        check_two_runs(p)


def test_python_before_and_after_clear():
    code = f"""
import asphtribo
from lammps import lammps
lmp = asphtribo.load(lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"]))
for k in range(2):
    lmp.commands_string('''{RUN}''')
    print("round", k, int(lmp.get_natoms()))
    lmp.command("clear")
# a script that starts with `plugin load` runs unchanged through the Python module
open("in.s", "w").write('''{SCRIPT}''')
lmp.file("in.s")
print("file", int(lmp.get_natoms()))
lmp.close()
"""
    p = run_python(code)
    assert p.returncode == 0, p.out[-3000:]
    assert "round 0 27" in p.out and "round 1 27" in p.out and "file 27" in p.out


def test_python_load_rejects_non_instance():
    p = run_python("import asphtribo\nasphtribo.load(object())\n")
    assert p.returncode != 0 and "expected an open lammps.lammps() instance" in p.out


def test_debian_lmp_lacks_the_style():
    lmp = shutil.which("lmp")
    if not lmp:
        pytest.skip("Debian's lmp is not installed")
    expect_error(RUN, r"Unrecognized atom style 'asph'", exe=lmp)


def test_plugin_shim_errors():
    expect_error("plugin load /tmp/other.so\n", r"plugin load /tmp/other.so: .*without the PLUGIN")
    expect_error("plugin unload pair asph\n", r"plugin unload: .*cannot be unloaded")
    expect_error("plugin clear\n", r"plugin clear: .*cannot be unloaded")
    expect_error("plugin frobnicate\n", r"Illegal plugin command: unknown keyword 'frobnicate'")
    expect_error("plugin\n", r"Illegal plugin command")
    expect_error("plugin load\n", r"Illegal plugin load command: no file name")
    p = run_lmp("plugin list\n")
    assert p.returncode == 0 and "atom style asph" in p.out
