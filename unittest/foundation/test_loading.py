"""The three ways of loading ASPH-TRIBO, each before and after `clear`:
plugin load in a LAMMPS with PLUGIN, the drop-in lmp_asph, and Python.
LAMMPS 29 Sep 2021 drops plugin styles at `clear`: the package registers them
again (a hook on LAMMPS::post_create). From 2022 on (tested: 4 Feb 2025) `clear`
unloads every plugin and LAMMPS_PLUGIN_PATH loads them again: the plugin follows
that native life cycle; lmp_asph and the Python module keep the hook."""

import os
import re
import shutil

import pytest

from asph_testutil import (LAMMPS_VERSION, LMP_ASPH, NATIVE_PLUGIN_CLEAR, PLUGIN,
                           PLUGIN_HOST_LMP, SOURCE, block_script, expect_error, new_lammps,
                           run_lmp, run_python)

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
    # 2022+: the plugin's directory in LAMMPS_PLUGIN_PATH is how plugins outlive `clear`
    ENV = {"LAMMPS_PLUGIN_PATH": os.path.dirname(os.path.abspath(PLUGIN))} \
        if NATIVE_PLUGIN_CLEAR else {}

    def test_host_version(self):
        # the host is the LAMMPS this build is against
        p = run_lmp("info configuration\n", exe=PLUGIN_HOST_LMP)
        assert p.returncode == 0 and f" / {LAMMPS_VERSION}" in p.out, p.out[-2000:]

    def test_before_and_after_clear(self):
        p = run_lmp(SCRIPT, exe=PLUGIN_HOST_LMP, env=self.ENV)
        check_two_runs(p)
        assert "ASPH-TRIBO" in p.out and "(plugin" in p.out

    def test_parameter_loop_with_clear(self):
        check_two_runs(run_lmp(LOOP, exe=PLUGIN_HOST_LMP, env=self.ENV), n=3)

    def test_without_plugin_load_the_style_is_unknown(self):
        # the host really lacks the styles: the tests above are not vacuous
        expect_error(RUN, r"Unrecognized atom style 'asph'", exe=PLUGIN_HOST_LMP)

    def test_plugin_on_two_ranks(self):
        p = run_lmp(SCRIPT, exe=PLUGIN_HOST_LMP, np=2, env=self.ENV)
        check_two_runs(p)

    @pytest.mark.skipif(not NATIVE_PLUGIN_CLEAR, reason="LAMMPS 2021 has no LAMMPS_PLUGIN_PATH")
    def test_auto_load_at_start_and_after_clear(self):
        # no `plugin load` at all: LAMMPS loads *plugin.so from the path itself
        p = run_lmp(RUN + "clear\n" + RUN, exe=PLUGIN_HOST_LMP, env=self.ENV)
        check_two_runs(p)
        assert p.out.count("Loaded 1 plugins from") >= 2, p.out[-3000:]

    @pytest.mark.skipif(not NATIVE_PLUGIN_CLEAR, reason="LAMMPS 2021 keeps no plugin list")
    def test_native_clear_unloads_without_the_path(self):
        # LAMMPS' own semantics: `clear` unloads plugins that were loaded by hand
        p = run_lmp(SCRIPT, exe=PLUGIN_HOST_LMP)
        assert p.returncode != 0 and p.out.count("natoms=27") == 1
        assert "Unrecognized atom style 'asph'" in p.out

    @pytest.mark.skipif(not NATIVE_PLUGIN_CLEAR, reason="LAMMPS 2021: tested as lmp_asph's shim")
    def test_native_plugin_list_and_unload(self):
        p = run_lmp(f"plugin load {PLUGIN}\nplugin list\nplugin unload pair asph\n"
                    "pair_style asph\n", exe=PLUGIN_HOST_LMP)
        assert "pair style plugin asph" in p.out and "fix style plugin tribo/spring" in p.out
        assert p.returncode != 0 and "Unrecognized pair style 'asph'" in p.out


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


def test_python_uses_this_builds_lammps():
    # the lammps module the tests import is the LAMMPS this build is against
    p = run_python("import asphtribo\nlmp = asphtribo.lammps(cmdargs=['-log', 'none', "
                   "'-screen', 'none'])\nprint('version', lmp.version())\n")
    assert p.returncode == 0 and f"version {LAMMPS_VERSION}" in p.out, p.out[-2000:]


# ---- the version in the load line: CMakeLists.txt's project(... VERSION x.y.z)

def cmake_version():
    src = SOURCE or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    with open(os.path.join(src, "CMakeLists.txt")) as f:
        return re.search(r"project\(\s*asphtribo\s+VERSION\s+([0-9][0-9.]*)", f.read()).group(1)


def lammps_date(number=LAMMPS_VERSION):
    """20210929 -> '29 Sep 2021', as LAMMPS prints its version."""
    months = "Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec".split()
    return "%d %s %d" % (number % 100, months[number // 100 % 100 - 1], number // 10000)


def load_line(out, how):
    lines = re.findall(r"^ASPH-TRIBO (\S+) loaded \((%s)[^)]*\) into LAMMPS ([^:]+): " % how,
                       out, re.M)
    assert len(lines) == 1, out[-3000:]            # once per instance, not after `clear`
    return lines[0][0], lines[0][2]


def test_load_line_shows_the_cmake_version_lmp_asph():
    p = run_lmp(SCRIPT)
    assert p.returncode == 0, p.out[-2000:]
    assert load_line(p.out, "lmp_asph") == (cmake_version(), lammps_date())


@pytest.mark.skipif(not PLUGIN_HOST_LMP or not os.path.exists(PLUGIN_HOST_LMP),
                    reason="no LAMMPS with PLUGIN was built (ASPHTRIBO_PLUGIN_HOST=OFF)")
def test_load_line_shows_the_cmake_version_plugin():
    p = run_lmp(f"plugin load {PLUGIN}\n", exe=PLUGIN_HOST_LMP)
    assert p.returncode == 0, p.out[-2000:]
    assert load_line(p.out, "plugin") == (cmake_version(), lammps_date())


def test_load_line_shows_the_cmake_version_python():
    p = run_python("import asphtribo\nlmp = asphtribo.lammps(cmdargs=['-log', 'none', "
                   "'-nocite'])\nprint('module', asphtribo.__version__)\nlmp.close()\n")
    assert p.returncode == 0, p.out[-2000:]
    assert load_line(p.out, "python") == (cmake_version(), lammps_date())
    assert "module %s" % cmake_version() in p.out


def test_python_load_rejects_non_instance():
    p = run_python("import asphtribo\nasphtribo.load(object())\n")
    assert p.returncode != 0 and "expected an open lammps.lammps() instance" in p.out


def test_debian_lmp_lacks_the_style():
    lmp = shutil.which("lmp")
    if not lmp:
        pytest.skip("Debian's lmp is not installed")
    expect_error(RUN, r"Unrecognized atom style 'asph'", exe=lmp)


@pytest.mark.skipif(NATIVE_PLUGIN_CLEAR, reason="this LAMMPS has PLUGIN: lmp_asph uses its "
                    "own plugin command (TestPluginLoad)")
def test_plugin_shim_errors():
    expect_error("plugin load /tmp/other.so\n", r"plugin load /tmp/other.so: .*without the PLUGIN")
    expect_error("plugin unload pair asph\n", r"plugin unload: .*cannot be unloaded")
    expect_error("plugin clear\n", r"plugin clear: .*cannot be unloaded")
    expect_error("plugin frobnicate\n", r"Illegal plugin command: unknown keyword 'frobnicate'")
    expect_error("plugin\n", r"Illegal plugin command")
    expect_error("plugin load\n", r"Illegal plugin load command: no file name")
    p = run_lmp("plugin list\n")
    assert p.returncode == 0 and "atom style asph" in p.out
