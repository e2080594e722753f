"""asphtribo-env.sh, the one step after the build that makes every documented command
run as printed: sourced in a shell with none of the package's paths, it finds lmp_asph,
the tools and the Python modules of this build; as root, mpirun runs without any
--allow-run-as-root; an example README's command runs from its folder; cmake --install
writes one for the installed files."""

import os
import re
import subprocess

import pytest

from asph_testutil import BUILD, PYTHON, SOURCE

ENV_SCRIPT = os.path.join(BUILD, "asphtribo-env.sh")
pytestmark = pytest.mark.skipif(not os.path.isfile(ENV_SCRIPT),
                                reason="no build tree with asphtribo-env.sh")


def bare_env():
    """A login-like environment: no PYTHONPATH, no MPI or package variables."""
    return {"HOME": os.environ.get("HOME", "/root"), "PATH": "/usr/local/bin:/usr/bin:/bin",
            "LANG": "C.UTF-8", "OMP_NUM_THREADS": "1",
            "OMPI_MCA_rmaps_base_oversubscribe": "1"}


def sh(script, cwd=None, env_script=ENV_SCRIPT):
    p = subprocess.run(["/bin/sh", "-c", '. "%s" && %s' % (env_script, script)], cwd=cwd,
                       capture_output=True, text=True, timeout=300, env=bare_env())
    p.out = p.stdout + p.stderr
    return p


def test_paths_and_modules():
    p = sh("command -v lmp_asph; command -v asph-build; command -v asph-sweep; "
           "echo $LAMMPS_PLUGIN_PATH; "
           "\"%s\" -c 'import asphtribo, asphtribo_tools; "
           "print(asphtribo.__file__); print(asphtribo_tools.__file__)'" % PYTHON)
    assert p.returncode == 0, p.out
    lines = p.stdout.split()
    assert lines[0] == os.path.join(BUILD, "lmp_asph")
    assert lines[1] == os.path.join(SOURCE, "tools", "asph-build")
    assert lines[2] == os.path.join(SOURCE, "tools", "asph-sweep")
    assert lines[3] == BUILD and os.path.exists(os.path.join(BUILD, "asphtriboplugin.so"))
    assert lines[4].startswith(os.path.join(BUILD, "python"))
    assert lines[5].startswith(os.path.join(SOURCE, "tools"))


def test_sourcing_twice_adds_nothing():
    p = sh('. "%s"; echo "$PATH"; echo "$PYTHONPATH"' % ENV_SCRIPT)
    path, pypath = p.stdout.splitlines()
    assert path.split(":").count(BUILD) == 1 and pypath.split(":").count(
        os.path.join(BUILD, "python")) == 1, p.out


def test_root_gets_the_open_mpi_variables_and_only_root():
    p = sh('echo "[$OMPI_ALLOW_RUN_AS_ROOT][$OMPI_ALLOW_RUN_AS_ROOT_CONFIRM]"')
    assert p.stdout.strip() == ("[1][1]" if os.geteuid() == 0 else "[][]"), p.out
    # not root: nothing set (id -u answered by a shell function)
    q = subprocess.run(["/bin/sh", "-c", 'id() { echo 1000; }; . "%s"; '
                        'echo "[$OMPI_ALLOW_RUN_AS_ROOT]"' % ENV_SCRIPT],
                       capture_output=True, text=True, env=bare_env())
    assert q.stdout.strip() == "[]", q.stdout + q.stderr


def test_mpirun_lmp_asph_as_printed(tmp_path):
    (tmp_path / "in.t").write_text("units micro\natom_style asph\nlattice sc 1\n"
                                   "region b block 0 2 0 2 0 2\ncreate_box 1 b\n"
                                   "create_atoms 1 box\nprint \"natoms=$(atoms)\"\n")
    p = sh("mpirun -np 2 lmp_asph -in in.t -log none", cwd=str(tmp_path))
    grid = re.search(r"(\d+) by (\d+) by (\d+) MPI processor grid", p.out)
    assert p.returncode == 0 and "natoms=8" in p.out, p.out[-3000:]
    assert grid and int(grid[1]) * int(grid[2]) * int(grid[3]) == 2, p.out[-3000:]


def test_an_example_readme_command_runs_from_its_folder():
    folder = os.path.join(SOURCE, "examples", "smooth")
    log = sorted(f for f in os.listdir(folder) if re.match(r"log\..*smooth\.g\+\+\.2$", f))[-1]
    p = sh("asph-analyze friction %s --skip-fraction 0.2" % log, cwd=folder)
    assert p.returncode == 0 and re.search(r"^mu \(c_fric\[3\]\): mean ", p.stdout, re.M), p.out


def test_the_install_has_its_own(tmp_path):
    pre = str(tmp_path / "prefix")
    p = subprocess.run(["cmake", "--install", BUILD, "--prefix", pre], capture_output=True,
                       text=True)
    assert p.returncode == 0, p.stdout + p.stderr
    script = os.path.join(pre, "bin", "asphtribo-env.sh")
    q = sh("command -v lmp_asph; command -v asph-plot; asph-build --version; "
           "\"%s\" -c 'import asphtribo, asphtribo_tools; "
           "print(asphtribo.plugin_path()); print(asphtribo_tools.__file__)'" % PYTHON,
           cwd=str(tmp_path), env_script=script)
    assert q.returncode == 0, q.out
    out = q.stdout.splitlines()
    assert out[0] == os.path.join(pre, "bin", "lmp_asph")
    assert out[1] == os.path.join(pre, "bin", "asph-plot")
    assert re.match(r"^asph-build \d+\.\d+\.\d+ \(ASPH-TRIBO\)$", out[2])
    assert out[3].startswith(pre) and os.path.exists(out[3])
    assert out[4].startswith(pre)
