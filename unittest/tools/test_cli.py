"""The command-line tools' common behaviour: --version prints the package's one
version (CMakeLists.txt's project()); an output in a folder that does not exist is
written there (the folder is made, by every tool that writes files); a malformed call
ends with one error line 'TOOL: error: ...' and exit status 2, never a traceback."""

import os
import re
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.environ.get("ASPHTRIBO_SOURCE") or os.path.dirname(os.path.dirname(HERE))
TOOLS = os.path.join(SRC, "tools")
from asph_testutil import PYTHON as PY  # noqa: E402
ERROR = re.compile(r"^asph-\w+(?: \w+)?: error: \S")


def tool(name, *args, cwd=None):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [TOOLS] + [d for d in env.get("PYTHONPATH", "").split(os.pathsep) if d])
    p = subprocess.run([PY, os.path.join(TOOLS, name), *args], cwd=cwd, capture_output=True,
                       text=True, timeout=120, env=env)
    p.out = p.stdout + p.stderr
    return p


def cmake_version():
    with open(os.path.join(SRC, "CMakeLists.txt")) as f:
        return re.search(r"project\(\s*asphtribo\s+VERSION\s+([0-9][0-9.]*)", f.read()).group(1)


NAMES = [n for n in ("asph-build", "asph-analyze", "asph-plot", "asph-sweep", "asph-figures")
         if os.path.exists(os.path.join(TOOLS, n))]


@pytest.mark.parametrize("name", NAMES)
def test_version_is_the_cmake_project_version(name):
    p = tool(name, "--version")
    assert p.returncode == 0 and p.stdout.strip() == "%s %s (ASPH-TRIBO)" % (name, cmake_version()), \
        p.out


@pytest.fixture()
def files(tmp_path):
    d = tmp_path
    (d / "ab.csv").write_text("a,b\n1,2\n3,4\n")
    (d / "fr.csv").write_text("Time,F_fri,F_nor\n" + "".join(
        "%g,%g,10\n" % (0.01 * i, 1 + (i % 3)) for i in range(30)))
    (d / "sweep.csv").write_text("point,load,status,mu_mean,elapsed_s,log,error\n"
                                 "1,1000,ok,0.1,1,log.a,\n2,2000,ok,0.2,1,log.b,\n"
                                 "3,3000,ok,0.3,1,log.c,\n")
    (d / "empty.log").write_text("")
    (d / "afile").write_text("a file, not a folder\n")
    (d / "in.ok").write_text("variable a equal 2*${x}\n")
    return d


def test_outputs_in_missing_folders_are_written(files):
    d = str(files)
    p = tool("asph-build", "-o", "new/dir/x.data", "--slider", "2", "2", "2", "--substrate",
             "4", "4", "2", "--info", "other/dir/x.json", cwd=d)
    assert p.returncode == 0, p.out
    for f in ("new/dir/x.data", "new/dir/x.groups", "other/dir/x.json"):
        assert os.path.getsize(os.path.join(d, f)) > 0, f
    # 4 + 4 x 4 x 2 particles (2 x 2 x 2 slider, 4 x 4 x 2 substrate)
    assert re.search(r"^40 atoms$", open(os.path.join(d, "new/dir/x.data")).read(), re.M)
    p = tool("asph-plot", "friction", "fr.csv", "-o", "figs/a/x.png", cwd=d)
    assert p.returncode == 0, p.out
    with open(os.path.join(d, "figs/a/x.png"), "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    p = tool("asph-plot", "load", "sweep.csv", "-o", "figs/b/y.png", cwd=d)
    assert p.returncode == 0 and os.path.exists(os.path.join(d, "figs/b/y.png")), p.out
    pytest.importorskip("lammps")
    p = tool("asph-sweep", "in.ok", "-v", "x", "3", "-r", "a", "-o", "runs/s/s.csv", "-q", cwd=d)
    assert p.returncode == 0, p.out
    rows = open(os.path.join(d, "runs/s/s.csv")).read().splitlines()
    assert rows[1].split(",")[2:4] == ["ok", "6.0"], rows
    assert os.path.isdir(os.path.join(d, "runs/s/s.logs"))


@pytest.mark.skipif("asph-figures" not in NAMES, reason="no asph-figures")
def test_figures_output_in_a_missing_folder(files):
    # a stand-in lmp_asph that fails at once: the summary is still written
    d = str(files)
    p = tool("asph-figures", "-o", "figs/new", "--only", "2a", "--np", "1", "--lmp", "/bin/false",
             cwd=d)
    assert p.returncode == 0 and os.path.getsize(os.path.join(d, "figs/new/summary.md")) > 0, p.out


MALFORMED = [
    ("asph-build",),                                              # no -o
    ("asph-build", "-o", "x.data", "--slider", "2", "2"),         # two of three sizes
    ("asph-build", "-o", "x.data", "--slider", "2.5", "2", "2"),  # not a site count
    ("asph-build", "-o", "x.data", "--substrate", "4", "3", "2"),  # odd NY
    ("asph-build", "-o", "afile/x.data", "--slider", "2", "2", "2", "--substrate", "4", "4",
     "2"),                                                        # a file as the folder
    ("asph-build", "-o", "x.data", "--rough", "top"),             # not a choice
    ("asph-analyze",),                                            # no subcommand
    ("asph-analyze", "friction", "missing.log"),
    ("asph-analyze", "friction", "empty.log"),
    ("asph-analyze", "friction", "ab.csv"),                       # no time, no forces
    ("asph-analyze", "friction", "fr.csv", "--skip-fraction", "half"),
    ("asph-analyze", "fit", "ab.csv", "--x", "nope"),
    ("asph-analyze", "energy", "fr.csv"),                         # no c_en columns
    ("asph-plot", "friction", "missing.log", "-o", "x.png"),
    ("asph-plot", "friction", "fr.csv"),                          # no -o
    ("asph-plot", "friction", "fr.csv", "--size", "big", "-o", "x.png"),
    ("asph-plot", "friction", "fr.csv", "-o", "afile/x.png"),
    ("asph-plot", "load", "ab.csv", "--x", "nope", "-o", "x.png"),
    ("asph-plot", "gtensor", "ab.csv", "-o", "x.png"),            # no G columns
    ("asph-plot", "nosuchfigure", "x"),
    ("asph-sweep", "missing.in", "-v", "x", "1", "-o", "s.csv"),
    ("asph-sweep", "in.ok", "-v", "x", "1", "1", "-o", "s.csv"),  # a value twice
    ("asph-sweep", "in.ok", "-v", "x", "-o", "s.csv"),            # no values
    ("asph-sweep", "in.ok", "-v", "x", "1", "-o", "s.csv", "--timeout", "soon"),
    ("asph-sweep", "in.ok", "-v", "x", "1", "-o", "ab.csv"),      # another sweep's CSV
    ("asph-sweep", "in.ok", "-v", "x", "--values-file", "nofile", "-o", "s.csv"),
    ("asph-sweep", "in.ok", "-v", "x", "1", "-o", "afile/s.csv"),
] + ([
    ("asph-figures", "--only", "9z", "--dry-run"),
    ("asph-figures", "--np", "two"),
    ("asph-figures", "--examples", "nowhere", "--dry-run"),
] if "asph-figures" in NAMES else [])


@pytest.mark.parametrize("call", MALFORMED, ids=[" ".join(c) for c in MALFORMED])
def test_a_malformed_call_gives_one_error_line(call, files):
    p = tool(*call, cwd=str(files))
    assert "Traceback" not in p.out, p.out
    assert p.returncode == 2, p.out
    errors = [l for l in p.stderr.splitlines() if "error" in l.lower()]
    assert len(errors) == 1 and ERROR.match(errors[0]), p.stderr
    assert p.stderr.rstrip().splitlines()[-1] == errors[0], p.stderr
    assert not os.path.exists(os.path.join(str(files), "s.csv"))
