"""Helpers shared by ASPH-TRIBO's LAMMPS-level tests (pytest).

Paths come from the environment that CTest sets (unittest/CMakeLists.txt).
Debian's LAMMPS aborts the process on any error, so scripts that are meant to
fail run in a subprocess (run_lmp / expect_error)."""

import os
import re
import subprocess
import sys
import tempfile

BUILD = os.environ.get("ASPHTRIBO_BUILD", "")
SOURCE = os.environ.get("ASPHTRIBO_SOURCE", "")
LMP_ASPH = os.environ.get("ASPHTRIBO_LMP_ASPH", "lmp_asph")
PLUGIN = os.environ.get("ASPHTRIBO_PLUGIN", "asphtriboplugin.so")
PLUGIN_HOST_LMP = os.environ.get("ASPHTRIBO_PLUGIN_HOST_LMP", "")
MPIEXEC = os.environ.get("ASPHTRIBO_MPIEXEC") or "mpirun"
# the python3 the build was configured with (CMake's Python3_EXECUTABLE)
PYTHON = os.environ.get("ASPHTRIBO_PYTHON") or sys.executable
# LAMMPS' version (YYYYMMDD) that this build is against; from 2022 on (tested: 4 Feb
# 2025) PLUGIN unloads plugins at `clear` and LAMMPS_PLUGIN_PATH reloads them
LAMMPS_VERSION = int(os.environ.get("ASPHTRIBO_LAMMPS_VERSION", "20210929"))
# where that LAMMPS' own lammps Python module is (empty: the python3's own)
LAMMPS_PYTHON_DIR = os.environ.get("ASPHTRIBO_LAMMPS_PYTHON_DIR", "")
NATIVE_PLUGIN_CLEAR = LAMMPS_VERSION >= 20220623
# C++ exceptions always on (8 Feb 2023+): a LAMMPS error raises in Python, not exit
EXCEPTIONS = LAMMPS_VERSION >= 20230208
# ASPHTRIBO_IN_LAMMPS=1: ASPHTRIBO_LMP_ASPH is LAMMPS' own lmp with the package built
# in (tools/install-into-lammps.sh, doc/in-lammps.md), which has no asphtribo Python
# module and no plugin; the tests that need them skip (new_lammps, run_python, IN_LAMMPS)
IN_LAMMPS = os.environ.get("ASPHTRIBO_IN_LAMMPS", "") == "1"
IN_LAMMPS_SKIP = "needs the asphtribo Python module or the plugin, which LAMMPS with the " \
                 "package built in does not have"


def skip_in_lammps():
    if IN_LAMMPS:
        import pytest
        pytest.skip(IN_LAMMPS_SKIP)


def by_version(v2021, v2025):
    """LAMMPS' own words for the same error where the two tested versions differ: the
    one this build's LAMMPS prints (LAMMPS 29 Sep 2021, or 2022 and later as in 4 Feb
    2025), so that an error case accepts only its own version's message"""
    return v2021 if LAMMPS_VERSION < 20220623 else v2025


def _cpu_flags():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("flags"):
                    return set(line.split(":")[1].split())
    except OSError:
        pass
    return set()


# the vector loops of pair_style asph that this CPU can run, widest (isa auto) first;
# `pair_style asph ... isa <name>` picks one, and one the CPU lacks is an error
# (doc/pair_asph.md)
_FLAGS = _cpu_flags()
ISAS = [i for i, ok in [("avx512", "avx512f" in _FLAGS),
                        ("avx2", "avx2" in _FLAGS and "fma" in _FLAGS),
                        ("baseline", True)] if ok]
# every vector loop the package has (doc/pair_asph.md), widest first
ALL_ISAS = ["avx512", "avx2", "baseline"]


def isa_params(default_too=True):
    """The vector loops as pytest parameters, each the CPU lacks skipped with a reason
    that names it, so that a passing run's summary (pytest -rs, as ctest runs it) says
    which loops were not tested. default_too=False: without the default loop
    (ISAS[0]), which the other tests run."""
    import pytest
    return [pytest.param(i, marks=pytest.mark.skipif(
                i not in ISAS, reason=f"vector loop {i} not tested: this CPU lacks it"))
            for i in ALL_ISAS if default_too or i != ISAS[0]]


# the isa keyword's value in the laws' tests (test_conservation, test_pair_reference,
# test_kinematics): test_every_loop.py runs them again with each narrower loop by
# setting this for its child pytest (a variable of the tests; pair asph reads none)
TEST_ISA = os.environ.get("ASPHTRIBO_TEST_ISA", "auto")
# the precision keyword's value in the tests that compare runs without a precision
# parameter of their own (test_parallel, test_threads); bench/precision.py sets it to
# run them in mixed
TEST_PRECISION = os.environ.get("ASPHTRIBO_TEST_PRECISION", "double")


def _local_rows_extract_atom():
    """The tests read and write local atoms through lammps.numpy.extract_atom(name),
    whose rows were nlocal up to LAMMPS 2024. Since 19 Nov 2024 the row count comes
    from extract_atom_size(): nlocal + nghost for some properties, and in 4 Feb 2025
    3 (a LAMMPS bug: LAMMPS_DOUBLE_2D returned as the size) for smd_data_9 and
    smd_stress, i.e. G and S. Here the default row count is nlocal again (ntypes + 1
    for mass), as it was; an explicit nelem is passed on unchanged."""
    try:
        from lammps import numpy_wrapper
    except ImportError:
        return
    cls = numpy_wrapper.numpy_wrapper
    if getattr(cls, "_asph_local_rows", False) or \
            "extract_atom_size" not in cls.extract_atom.__code__.co_names:
        return
    original = cls.extract_atom

    def extract_atom(self, name, dtype=numpy_wrapper.LAMMPS_AUTODETECT,
                     nelem=numpy_wrapper.LAMMPS_AUTODETECT,
                     dim=numpy_wrapper.LAMMPS_AUTODETECT):
        if nelem == numpy_wrapper.LAMMPS_AUTODETECT:
            nelem = self.lmp.extract_global("ntypes") + 1 if name == "mass" \
                else self.lmp.extract_global("nlocal")
        return original(self, name, dtype, nelem, dim)

    cls.extract_atom = extract_atom
    cls._asph_local_rows = True


_local_rows_extract_atom()


def clean_env():
    """The environment for a child LAMMPS: without the variables that an MPI
    initialised in this (pytest) process leaves behind, which break mpirun."""
    keep = ("OMPI_ALLOW_RUN_AS_ROOT", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM",
            "OMPI_MCA_rmaps_base_oversubscribe")
    return {k: v for k, v in os.environ.items()
            if k in keep or not k.startswith(("OMPI_", "PMIX_", "OPAL_", "PRTE_"))}


def mpi_prefix(np):
    if np <= 1:
        return []
    return [MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-np", str(np)]


def run_lmp(script, np=1, exe=None, args=(), cwd=None, timeout=600, env=None):
    """Run an input script (text) with lmp_asph (or `exe`), with `env` added to the
    environment; returns CompletedProcess with .stdout/.stderr as text and .out = both."""
    cwd = cwd or tempfile.mkdtemp(prefix="asph-")
    path = os.path.join(cwd, "in.test")
    with open(path, "w") as f:
        f.write(script)
    cmd = mpi_prefix(np) + [exe or LMP_ASPH, "-in", path, "-log", "none", *args]
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout,
                       env={**clean_env(), **(env or {})})
    p.out = p.stdout + p.stderr
    p.cwd = cwd
    return p


def run_python(code, np=1, cwd=None, timeout=600, env=None):
    """Run Python code (text) with PYTHON, optionally under mpirun, with `env`
    added to the environment."""
    skip_in_lammps()
    cwd = cwd or tempfile.mkdtemp(prefix="asph-")
    path = os.path.join(cwd, "script.py")
    with open(path, "w") as f:
        # the child's extract_atom gives local rows too (_local_rows_extract_atom)
        f.write("import asph_testutil  # noqa: F401\n" + code)
    p = subprocess.run(mpi_prefix(np) + [PYTHON, path], cwd=cwd, capture_output=True,
                       text=True, timeout=timeout, env={**clean_env(), **(env or {})})
    p.out = p.stdout + p.stderr
    p.cwd = cwd
    return p


# what a crash prints (a LAMMPS error prints none of these)
CRASH_TEXTS = ("Segmentation", "Aborted", "terminate called", "core dumped",
               "Floating point exception", "Bus error")


def expect_error(script, pattern, **kw):
    """Run `script`; assert it fails with a LAMMPS 'ERROR' line matching `pattern`
    (a regular expression), no crash text, exit status 1 (LAMMPS' error exit, also
    under mpirun). Returns the error line."""
    p = run_lmp(script, **kw)
    assert p.returncode != 0, "expected failure, got success:\n" + p.out[-3000:]
    assert p.returncode == 1, f"exit status {p.returncode}, not 1:\n" + p.out[-3000:]
    for text in CRASH_TEXTS:
        assert text not in p.out, f"crash text {text!r}:\n" + p.out[-3000:]
    lines = [l for l in p.out.splitlines() if "ERROR" in l]
    assert lines, "no ERROR line:\n" + p.out[-3000:]
    assert any(re.search(pattern, l) for l in lines), \
        "no ERROR matching %r in:\n%s" % (pattern, "\n".join(lines))
    return next(l for l in lines if re.search(pattern, l))


def new_lammps(*extra):
    """A lammps.lammps() instance with ASPH-TRIBO registered, quiet."""
    skip_in_lammps()
    import asphtribo
    return asphtribo.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite", *extra])


def block_script(n=4, spacing=1.0, extra=""):
    """A simple-cubic n^3 block of asph atoms (units micro, mass 1.061 pg); G, S,
    rho, u are left at their create_atoms defaults (zero)."""
    return f"""units micro
atom_style asph
atom_modify map array
lattice sc {spacing}
region box block 0 {n} 0 {n} 0 {n}
create_box 1 box
create_atoms 1 box
mass 1 1.061
{extra}
"""


def free_block(n, mass=1.061):
    """Commands for a simple-cubic block (spacing 1 um) of n or (nx, ny, nz) asph
    atoms with free (s s s) boundaries and ghost velocities, units micro."""
    nx, ny, nz = (n, n, n) if isinstance(n, int) else n
    return f"""units micro
atom_style asph
atom_modify map array
boundary s s s
comm_modify vel yes
lattice sc 1.0
region box block 0 {nx} 0 {ny} 0 {nz}
create_box 1 box
create_atoms 1 box
mass 1 {mass}
"""


def run_smooth_example(workdir, args=(), np=1, inp="in.smooth", log="log.run", timeout=850,
                       env=None, exe=None):
    """Run examples/smooth's input (or another, e.g. ../common/in.resume) in `workdir`
    with copies of its data files, the shared inputs of examples/common and the
    material file; `args` are NAME VALUE pairs for -var (e.g. isa avx2), `env` is added
    to the environment, `exe` runs instead of lmp_asph. Returns the log's path; asserts
    the run succeeded."""
    import shutil
    src = SOURCE or os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ex = os.path.join(src, "examples")
    os.makedirs(workdir, exist_ok=True)
    for f in ("smooth-small.data", "smooth-small.groups", "in.smooth"):
        shutil.copy(os.path.join(ex, "smooth", f), workdir)
    cmd = mpi_prefix(np) + [exe or LMP_ASPH, "-in", inp, "-var", "common", os.path.join(ex, "common"),
                            "-var", "pot", os.path.join(src, "potentials", "SiO2_alpha.asph"),
                            "-log", log, "-screen", "none"]
    for k, v in zip(args[::2], args[1::2]):
        cmd += ["-var", k, str(v)]
    p = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, timeout=timeout,
                       env={**clean_env(), **(env or {})})
    path = os.path.join(workdir, log)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:] + \
        (open(path).read()[-3000:] if os.path.exists(path) else "")
    return path


# two runs' thermo tables (lists of asphtribo_tools.analysis.read_log tables) compared
def assert_thermo_close(got, want, rtol=1e-7):
    """every row of every stage of `got` against the row of the same step in `want`
    (a run at least as long), by column name, timings such as CPULeft left out, to
    rtol relative or rtol of the column's scale in `want`"""
    import numpy as np
    assert len(got) == len(want)
    scale = {}
    for w in want:
        for c, m in zip(w["columns"], np.abs(w["data"]).max(axis=0)):
            scale[c] = max(scale.get(c, 0.0), m)
    for g, w in zip(got, want):
        steps, gi, wi = np.intersect1d(g["data"][:, g["columns"].index("Step")],
                                       w["data"][:, w["columns"].index("Step")],
                                       return_indices=True)
        # (a shorter run's last row is at its own last step)
        assert len(steps) >= len(g["data"]) - 1, w["columns"]
        cols = [k for k, c in enumerate(w["columns"]) if "CPU" not in c]
        idx = [g["columns"].index(w["columns"][k]) for k in cols]
        gd, wd = g["data"][gi][:, idx], w["data"][wi][:, cols]
        atol = rtol * np.array([scale[w["columns"][k]] for k in cols])
        bad = np.abs(gd - wd) > rtol * np.abs(wd) + atol
        assert not bad.any(), "%s: at steps %s" % (w["columns"], steps[bad.any(axis=1)][:5])
