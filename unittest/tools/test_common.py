"""asphtribo_tools.common, the helpers the tools share: the error line of a log, the
child environment, number formatting; and the package's shape: no module reaches
into another's private names, no import circle, no function over 80 lines."""

import ast
import math
import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
if TOOLS not in sys.path:
    sys.path.insert(0, TOOLS)

from asphtribo_tools import common as C  # noqa: E402

PKG = os.path.join(TOOLS, "asphtribo_tools")
MODULES = sorted(f[:-3] for f in os.listdir(PKG) if f.endswith(".py"))


# ---- the first error of a run

LOG = """LAMMPS (29 Sep 2021 - Update 2)
variable ERROR_COUNT equal 0
print "no ERROR here: ${ERROR_COUNT}"
no ERROR here: 0
WARNING: the word ERROR inside a warning is not an error (src/x.cpp:1)
ERROR on proc 0: Bad atom coordinate (src/read_data.cpp:1170)
ERROR: a later one
"""


def test_first_error_is_the_first_line_that_starts_with_error(tmp_path):
    log = tmp_path / "log"
    log.write_text(LOG)
    assert C.first_error(str(log)) == \
        "ERROR on proc 0: Bad atom coordinate (src/read_data.cpp:1170)"


def test_first_error_after_a_python_exception_name(tmp_path):
    out = tmp_path / "out"
    out.write_text('Traceback (most recent call last):\n  File "w.py", line 3, in <module>\n'
                   '    lmp.file("in.x")\nException: ERROR: Unknown command: bogus (src/'
                   'input.cpp:363)\n')
    assert C.first_error(str(out)) == \
        "Exception: ERROR: Unknown command: bogus (src/input.cpp:363)"


def test_first_error_searches_the_files_in_order(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    a.write_text("Step Temp\n0 1\n")
    b.write_text("  ERROR: from b  \n")
    assert C.first_error(str(tmp_path / "missing"), str(a), str(b)) == "ERROR: from b"
    a.write_text("ERROR: from a\n")
    assert C.first_error(str(a), str(b)) == "ERROR: from a"
    assert C.first_error(str(tmp_path / "missing")) == ""


def test_first_error_past_two_megabytes(tmp_path):
    """A run that fails late: its error line comes after megabytes of thermo output."""
    log = tmp_path / "log"
    log.write_text("Step Time c_fric[3]\n" + "1000 0.5 0.1375\n" * 200000 +
                   "ERROR: Lost atoms: original 832 current 831 (src/thermo.cpp:481)\n")
    assert os.path.getsize(log) > 2_000_000
    assert C.first_error(str(log)).startswith("ERROR: Lost atoms")


# ---- the child environment

def test_child_env_drops_the_mpi_job_and_keeps_the_user_settings(monkeypatch):
    for k, v in (("OMPI_COMM_WORLD_SIZE", "2"), ("PMI_RANK", "1"), ("PMIX_NAMESPACE", "x"),
                 ("HYDRA_CONTROL_FD", "7"), ("PRTE_MCA_x", "1"), ("OPAL_PREFIX", "/o"),
                 ("OMPI_MCA_rmaps_base_oversubscribe", "1"), ("MY_SETTING", "kept")):
        monkeypatch.setenv(k, v)
    monkeypatch.delenv("OMP_NUM_THREADS", raising=False)
    monkeypatch.delenv("PYTHONPATH", raising=False)
    env = C.child_env()
    for k in ("OMPI_COMM_WORLD_SIZE", "PMI_RANK", "PMIX_NAMESPACE", "HYDRA_CONTROL_FD",
              "PRTE_MCA_x", "OPAL_PREFIX", "OMP_NUM_THREADS", "PYTHONPATH"):
        assert k not in env, k
    assert env["OMPI_MCA_rmaps_base_oversubscribe"] == "1" and env["MY_SETTING"] == "kept"
    assert C.child_env(ranks=2)["OMP_NUM_THREADS"] == "1"
    monkeypatch.setenv("OMP_NUM_THREADS", "3")
    assert C.child_env(ranks=2)["OMP_NUM_THREADS"] == "3"
    assert C.child_env(tools_path=True)["PYTHONPATH"] == TOOLS
    monkeypatch.setenv("PYTHONPATH", "/a:/b")
    assert C.child_env(tools_path=True)["PYTHONPATH"] == TOOLS + ":/a:/b"


@pytest.mark.parametrize("uid", [0, 1000])
def test_child_env_lets_mpirun_run_as_root_only(monkeypatch, uid):
    monkeypatch.delenv("OMPI_ALLOW_RUN_AS_ROOT", raising=False)
    monkeypatch.delenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", raising=False)
    monkeypatch.setattr(os, "geteuid", lambda: uid)
    env = C.child_env()
    want = "1" if uid == 0 else None
    assert env.get("OMPI_ALLOW_RUN_AS_ROOT") == want
    assert env.get("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM") == want


# ---- numbers

def test_number_formats():
    assert C.fmt_g(1 / 3) == "0.333333" and C.fmt_g(2.0e-9) == "2e-09"
    assert C.fmt_g(None) == "nan" and C.fmt_g(math.nan) == "nan"
    assert C.fmt_g(None, none="-") == "-" and C.fmt_g(12345.678, 4) == "1.235e+04"
    assert C.fmt_short(0.13761) == "0.1376" and C.fmt_short(0.000456) == "0.00046"
    assert C.fmt_short(0) == "0" and C.fmt_short(None) == "-"
    assert C.fmt_short(math.inf) == "nan" and C.fmt_short(-2.5e-7) == "-2.5e-07"
    v = 0.1 + 0.2
    assert float(C.fmt_exact(v)) == v and C.fmt_exact(v) != "%.15g" % v
    assert C.fmt_exact(None) == "" and C.fmt_exact(3) == "3" and C.fmt_exact("ok") == "ok"


# ---- the package's shape

def _trees():
    return {m: ast.parse(open(os.path.join(PKG, m + ".py")).read(), m) for m in MODULES}


def _imports(tree):
    """The package's modules that `tree` imports (at the top or inside functions)."""
    got = set()
    for n in ast.walk(tree):
        if isinstance(n, ast.ImportFrom) and (n.level == 1 or n.module == "asphtribo_tools"):
            if n.module and n.level == 1:
                got.add(n.module.split(".")[0])
            else:
                got |= {a.name for a in n.names if a.name in MODULES}
        elif isinstance(n, ast.Import):
            got |= {a.name.split(".")[1] for a in n.names
                    if a.name.startswith("asphtribo_tools.")}
    return got & set(MODULES)


def import_cycles(graph):
    """The import circles of {module: {imported modules}}, each as a path."""
    cycles, state = [], {}

    def visit(m, path):
        state[m] = 1
        for d in sorted(graph.get(m, ())):
            if state.get(d) == 1:
                cycles.append(path[path.index(d):] + [d])
            elif d not in state:
                visit(d, path + [d])
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [m])
    return cycles


def test_no_import_circle():
    graph = {m: _imports(t) - {m} for m, t in _trees().items()}
    assert graph["plots"] >= {"analysis"}      # the scan sees imports
    assert import_cycles(graph) == [], graph
    assert graph["common"] <= {"__init__"}


def test_the_cycle_finder_finds_one():
    assert import_cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == \
        [["a", "b", "c", "a"]]


def test_no_module_uses_another_modules_private_name():
    bad = []
    for m, t in _trees().items():
        for n in ast.walk(t):
            if (isinstance(n, ast.Attribute) and isinstance(n.value, ast.Name)
                    and n.value.id in MODULES and n.attr.startswith("_")
                    and not n.attr.startswith("__")):
                bad.append("%s: %s.%s" % (m, n.value.id, n.attr))
            if isinstance(n, ast.ImportFrom) and n.level == 1 and n.module:
                bad += ["%s: from .%s import %s" % (m, n.module, a.name) for a in n.names
                        if a.name.startswith("_") and not a.name.startswith("__")]
    assert not bad, bad


def test_no_function_over_80_lines():
    long = ["%s.%s: %d lines" % (m, n.name, n.end_lineno - n.lineno + 1)
            for m, t in _trees().items() for n in ast.walk(t)
            if isinstance(n, ast.FunctionDef) and n.end_lineno - n.lineno + 1 > 80]
    assert not long, long
