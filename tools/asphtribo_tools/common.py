"""What the tools share: the first error of a LAMMPS run, the environment of a child
process, number formatting and the plotting set-up. Imports nothing of the other
modules (each of them may import it)."""

import math
import os
import re

# A LAMMPS error line: "ERROR: ..." or "ERROR on proc N: ..." at the start of a line,
# or the same after a Python exception's name ("Exception: ERROR: ...": a LAMMPS with
# C++ exceptions raising through the lammps module). An echoed input line that only
# contains the word (a variable name, a string) is not one.
ERROR_LINE = re.compile(r"^\s*(?:[A-Za-z_][\w.]*: )?ERROR\b")

# what a surrounding MPI job leaves in the environment (a child mpirun or MPI
# singleton would take it as its own), and the user's Open MPI settings kept of it
MPI_PREFIXES = ("OMPI_", "PMIX_", "OPAL_", "PRTE_", "PMI_", "HYDRA_")
MPI_KEEP = ("OMPI_ALLOW_RUN_AS_ROOT", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM",
            "OMPI_MCA_rmaps_base_oversubscribe")

# the folder holding the asphtribo_tools package
TOOLS_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def first_error(*paths):
    """The first error line (ERROR_LINE) of the files `paths`, searched in that order,
    without its surrounding white space; "" when there is none. A file that cannot be
    read is skipped."""
    for p in paths:
        try:
            with open(p, errors="replace") as f:
                for line in f:
                    if ERROR_LINE.match(line):
                        return line.strip()
        except OSError:
            pass
    return ""


def child_env(ranks=1, tools_path=False):
    """The environment for a child process (lmp_asph, mpirun, a Python worker): ours
    without the variables of a surrounding MPI job (MPI_PREFIXES, except MPI_KEEP); as
    root, Open MPI's switches that let mpirun run (it refuses root otherwise); with
    ranks > 1, OMP_NUM_THREADS=1 unless set (the ranks fill the cores); tools_path:
    TOOLS_DIR first on PYTHONPATH (a child ``python3 -m asphtribo_tools...``)."""
    env = {k: v for k, v in os.environ.items()
           if k in MPI_KEEP or not k.startswith(MPI_PREFIXES)}
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    if ranks > 1:
        env.setdefault("OMP_NUM_THREADS", "1")
    if tools_path:
        env["PYTHONPATH"] = TOOLS_DIR + (os.pathsep + env["PYTHONPATH"]
                                         if env.get("PYTHONPATH") else "")
    return env


# ---------------------------------------------------------------------------- numbers

def fmt_g(v, digits=6, none="nan"):
    """A number for people: `digits` significant digits (%g; NaN as nan); None as
    `none`."""
    return none if v is None else "%.*g" % (digits, v)


def fmt_short(v):
    """A number for a summary cell: 4 significant digits, 2 below 1e-3 (0 as 0); None
    as -, a float that is not finite as nan."""
    if v is None:
        return "-"
    if isinstance(v, float) and not math.isfinite(v):
        return "nan"
    return "%.4g" % v if abs(v) >= 1e-3 or v == 0 else "%.2g" % v


def fmt_exact(v):
    """A value for a CSV cell that reads back as the same number: a float by repr
    (up to 17 digits), None as the empty cell, anything else by str."""
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v)
    return str(v)


# ---------------------------------------------------------------------------- plots

def pyplot():
    """matplotlib.pyplot on the Agg backend: PNG files, no display needed."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save_png(fig, path, dpi=100):
    """Write the figure `fig` as PNG to `path` at `dpi` (its folder made if missing,
    the figure's size kept: no tight bounding box), close it; returns `path`."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=dpi, format="png")
    pyplot().close(fig)
    return path
