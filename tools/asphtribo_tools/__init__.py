"""ASPH-TRIBO's Python tools: system builder, sweep runner, analysis and plots.

Modules (each has a command-line front end in ``tools/``):

* :mod:`asphtribo_tools.builder`  -- ``asph-build``: slider/substrate data files from the
  coarse-grained alpha-SiO2 cell (model.md 9), smooth or sinusoidal contact.
* :mod:`asphtribo_tools.sweep`    -- ``asph-sweep``: one LAMMPS input, one run per value
  of an input variable, results to CSV, resumable, MPI aware.
* :mod:`asphtribo_tools.analysis` -- ``asph-analyze``: steady-state mu statistics,
  stick/slip durations, linear fits against load and roughness.
* :mod:`asphtribo_tools.plots`    -- ``asph-plot``: the paper's figures as PNG.

Only numpy and matplotlib (Debian's python3-* packages) are needed; the sweep runner
also needs Debian's python3-lammps (and ASPH-TRIBO's ``asphtribo`` module for the
package's styles). See doc/tools.md.
"""

__version__ = "0.1.0"
