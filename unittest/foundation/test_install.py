"""cmake --install puts the plugin, lmp_asph, the Python module, potentials/ and
the docs under the prefix, and the installed copies work on their own."""

import os
import subprocess

import pytest

from asph_testutil import (BUILD, LAMMPS_PYTHON_DIR, PLUGIN_HOST_LMP, PYTHON, SOURCE,
                           clean_env, run_lmp)

SCRIPT = """plugin load {plugin}
units micro
atom_style asph
lattice sc 1.0
region box block 0 3 0 3 0 3
create_box 1 box
create_atoms 1 box
mass 1 1.061
pair_style zero 1.5
pair_coeff * *
run 1
print "natoms=$(atoms)"
"""


@pytest.fixture(scope="module")
def prefix(tmp_path_factory):
    pre = str(tmp_path_factory.mktemp("prefix"))
    p = subprocess.run(["cmake", "--install", BUILD, "--prefix", pre], capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
    return pre


def find(prefix, name):
    for root, _, files in os.walk(prefix):
        if name in files:
            return os.path.join(root, name)
    raise AssertionError(f"{name} not installed under {prefix}")


def test_files_are_installed(prefix):
    assert os.access(os.path.join(prefix, "bin", "lmp_asph"), os.X_OK)
    find(prefix, "asphtriboplugin.so")
    find(prefix, "__init__.py")
    assert os.path.isdir(os.path.join(prefix, "share", "doc", "asphtribo"))
    assert os.path.isfile(os.path.join(prefix, "share", "doc", "asphtribo", "README.md"))
    assert os.path.isdir(os.path.join(prefix, "share", "asphtribo", "potentials"))
    for tool in ("asph-build", "asph-sweep", "asph-analyze", "asph-plot"):
        assert os.access(os.path.join(prefix, "bin", tool), os.X_OK)
    find(prefix, "builder.py")


def test_installed_tool_runs(prefix, tmp_path):
    env = clean_env()
    env["PYTHONPATH"] = os.path.dirname(os.path.dirname(find(prefix, "builder.py")))
    p = subprocess.run([os.path.join(prefix, "bin", "asph-build"), "--help"], capture_output=True,
                       text=True, env=env, cwd=str(tmp_path))
    assert p.returncode == 0 and "usage" in p.stdout.lower(), p.stdout + p.stderr


def test_installed_lmp_asph_runs(prefix):
    plugin = find(prefix, "asphtriboplugin.so")
    p = run_lmp(SCRIPT.format(plugin=plugin), exe=os.path.join(prefix, "bin", "lmp_asph"))
    assert p.returncode == 0 and "natoms=27" in p.out, p.out[-2000:]


@pytest.mark.skipif(not PLUGIN_HOST_LMP or not os.path.exists(PLUGIN_HOST_LMP),
                    reason="no LAMMPS with PLUGIN was built")
def test_installed_plugin_loads(prefix):
    plugin = find(prefix, "asphtriboplugin.so")
    p = run_lmp(SCRIPT.format(plugin=plugin), exe=PLUGIN_HOST_LMP)
    assert p.returncode == 0 and "natoms=27" in p.out and "(plugin)" in p.out, p.out[-2000:]


def test_installed_python_module(prefix, tmp_path):
    pydir = os.path.dirname(os.path.dirname(find(prefix, "_config.py")))
    code = (
        "import asphtribo, os\n"
        f"assert asphtribo.__file__.startswith({prefix!r}), asphtribo.__file__\n"
        f"assert asphtribo.plugin_path().startswith({prefix!r}), asphtribo.plugin_path()\n"
        "assert os.path.exists(asphtribo.plugin_path())\n"
        "lmp = asphtribo.lammps(cmdargs=['-log', 'none', '-screen', 'none'])\n"
        "lmp.commands_string('''units micro\\natom_style asph\\nlattice sc 1\\n"
        "region b block 0 2 0 2 0 2\\ncreate_box 1 b\\ncreate_atoms 1 box''')\n"
        "print('natoms', int(lmp.get_natoms()))\n")
    env = clean_env()
    # the installed module only, not the build tree's (and that LAMMPS' lammps module)
    env["PYTHONPATH"] = ":".join(d for d in (LAMMPS_PYTHON_DIR, pydir) if d)
    env.pop("ASPHTRIBO_PLUGIN", None)
    p = subprocess.run([PYTHON, "-c", code], capture_output=True, text=True, env=env,
                       cwd=str(tmp_path))
    assert p.returncode == 0 and "natoms 8" in p.stdout, p.stdout + p.stderr
