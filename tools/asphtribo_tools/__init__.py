"""ASPH-TRIBO's Python tools: system builder, sweep runner, analysis and plots.

Modules (each has a command-line front end in ``tools/``):

* :mod:`asphtribo_tools.builder`  -- ``asph-build``: slider/substrate data files from the
  coarse-grained alpha-SiO2 cell (doc/model.md section 9), smooth or sinusoidal contact.
* :mod:`asphtribo_tools.sweep`    -- ``asph-sweep``: one LAMMPS input, one run per value
  of an input variable, results to CSV, resumable, MPI aware.
* :mod:`asphtribo_tools.analysis` -- ``asph-analyze``: steady-state mu statistics,
  stick/slip durations, linear fits against load and roughness.
* :mod:`asphtribo_tools.plots`    -- ``asph-plot``: the paper's figures as PNG.
* :mod:`asphtribo_tools.figures`  -- ``asph-figures``: every quantitative figure of the
  paper by one command (runs the examples' small systems; tables beside the paper's).
* :mod:`asphtribo_tools.common`   -- what the tools share: a run's error line, the
  environment of the runs they start, number formats, the plot set-up.

Only numpy and matplotlib (Debian's python3-* packages) are needed; the sweep runner
also needs Debian's python3-lammps (and ASPH-TRIBO's ``asphtribo`` module for the
package's styles). See doc/tools.md.
"""

import os
import re


def _read_version():
    """The package's one version number, CMake's project(asphtribo VERSION x.y.z): read
    from the source tree's CMakeLists.txt (tools/ run from a checkout), else from the
    asphtribo module that the build or install generated (its _config.VERSION)."""
    cm = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "CMakeLists.txt")
    try:
        with open(cm) as f:
            m = re.search(r"project\(\s*asphtribo\s+VERSION\s+([0-9][0-9.]*)", f.read())
        if m:
            return m.group(1)
    except OSError:
        pass
    try:
        from asphtribo import _config
        return _config.VERSION
    except ImportError:
        return "unknown"


__version__ = _read_version()


def add_version(parser):
    """--version for a tool's argparse parser: prints 'PROG VERSION (ASPH-TRIBO)'."""
    parser.add_argument("--version", action="version",
                        version="%(prog)s " + __version__ + " (ASPH-TRIBO)",
                        help="print the version (ASPH-TRIBO's, as in CMakeLists.txt) and exit")
