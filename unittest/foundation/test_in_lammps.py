"""ASPH-TRIBO built into LAMMPS as a package (tools/install-into-lammps.sh, then LAMMPS'
own CMake with -D PKG_ASPH-TRIBO=on; doc/in-lammps.md). Runs when ASPHTRIBO_IN_LAMMPS=1
and ASPHTRIBO_LMP_ASPH is that LAMMPS' `lmp` (the in-tree stage of
tools/install-and-test.sh); skipped otherwise.

- `lmp -h` lists ASPH-TRIBO among the installed packages and every style of the package
  under its kind: they come from LAMMPS' own style headers (AtomStyle, PairStyle,
  FixStyle, ComputeStyle, CommandStyle blocks);
- none of the loading code (src/loaders) is in it: no plugin entry point, no
  registration or clear-hook symbol, and the `plugin` command of a LAMMPS without the
  PLUGIN package is LAMMPS' unknown command, not lmp_asph's stand-in;
- the material file is found by name (install-into-lammps.sh put it into LAMMPS'
  potentials/, which the package searches);
- the smooth example, shortened (300 + 20 preparation steps, 0.02 us of sliding), gives
  the same thermo values and the same final per-atom x, v, G, S, rho, u (printed with
  17 digits) as lmp_asph with the package loaded into the same LAMMPS version from
  outside (ASPHTRIBO_PLUGIN_LMP_ASPH), on 1 and 2 ranks, to RTOL of each column's
  scale.

Run it alone (LMP25: a LAMMPS 4 Feb 2025 built with the package, B25: the package
built against the same version):
    ASPHTRIBO_IN_LAMMPS=1 ASPHTRIBO_LMP_ASPH=LMP25/lmp ASPHTRIBO_SOURCE=$PWD \\
    ASPHTRIBO_PLUGIN_LMP_ASPH=B25/lmp_asph PYTHONPATH=tools:unittest \\
        python3 -m pytest -q unittest/foundation/test_in_lammps.py
"""

import os
import re
import subprocess

import numpy as np
import pytest

from asph_testutil import (IN_LAMMPS, LMP_ASPH, SOURCE, assert_thermo_close, clean_env,
                           run_lmp, run_smooth_example)

pytestmark = pytest.mark.skipif(not IN_LAMMPS, reason="ASPHTRIBO_IN_LAMMPS=1 not set: "
                                "ASPHTRIBO_LMP_ASPH is not a LAMMPS with the package built in")

PLUGIN_LMP_ASPH = os.environ.get("ASPHTRIBO_PLUGIN_LMP_ASPH", "")
SRC = SOURCE or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# the agreement asked of the two builds, relative to each column's largest magnitude
RTOL = 1e-12

STYLES = {"Atom styles": ["asph"], "Pair styles": ["asph"],
          "Fix styles": ["asph", "tribo/contact", "tribo/damp", "tribo/spring"],
          "Compute styles": ["asph/atom", "tribo/energy", "tribo/friction"],
          "Command styles": ["asph_shape"]}


def help_sections(text):
    """{section title: [names]} of `lmp -h`'s style lists"""
    out, title = {}, None
    for line in text.splitlines():
        m = re.match(r"^\* (.+?):?\s*$", line)
        if m:
            title = m.group(1).strip()
            out[title] = []
        elif title and line.strip() and not line.startswith(("-", "=")):
            out[title] += line.split()
    return out


def test_help_lists_the_package_and_its_styles():
    p = subprocess.run([LMP_ASPH, "-h"], capture_output=True, text=True, env=clean_env(),
                       timeout=60)
    assert p.returncode == 0, p.stdout + p.stderr
    pkgs = p.stdout.split("Installed packages:")[1].split("List of individual style")[0]
    assert "ASPH-TRIBO" in pkgs.split(), pkgs
    sections = help_sections(p.stdout)
    for kind, names in STYLES.items():
        found = [t for t, v in sections.items() if t.lower().startswith(kind.lower())]
        assert found, "no section %r in lmp -h: %s" % (kind, list(sections))
        missing = [n for n in names if n not in sections[found[0]]]
        assert not missing, "%s lacks %s" % (kind, missing)


def _package_binary():
    """where the package's code is: lmp itself (static LAMMPS), or the liblammps it
    links (shared LAMMPS)"""
    ldd = subprocess.run(["ldd", LMP_ASPH], capture_output=True, text=True, timeout=60)
    for line in ldd.stdout.splitlines():
        if line.split() and line.split()[0].startswith("liblammps") and "=>" in line:
            return line.split("=>")[1].split()[0]
    return LMP_ASPH


def test_no_loader_code_is_compiled_in():
    binary = _package_binary()
    nm = subprocess.run(["nm", "-C", binary], capture_output=True, text=True, timeout=120)
    if nm.returncode != 0 or not nm.stdout:
        nm = subprocess.run(["nm", "-C", "-D", binary], capture_output=True, text=True,
                            timeout=120)
    syms = nm.stdout
    assert "PairASPH::compute" in syms, "nm sees no package code in " + binary
    for name in ("lammpsplugin_init", "asphtribo::register_styles",
                 "asphtribo::install_post_create_hook", "CommandPluginShim"):
        assert name not in syms, name + " is compiled into " + binary


def test_plugin_command_is_lammps_own():
    p = run_lmp("plugin list\n")
    have_plugin = "PLUGIN" in subprocess.run([LMP_ASPH, "-h"], capture_output=True,
                                             text=True, env=clean_env()).stdout.split(
        "Installed packages:")[1].split("List of individual style")[0].split()
    if have_plugin:
        assert p.returncode == 0, p.out[-2000:]
    else:
        assert p.returncode != 0 and re.search(r"ERROR: Unknown command: plugin", p.out), \
            p.out[-2000:]


SHORT = ["teq", 300, "neq", 20, "slide", 0.02, "every", 10, "rsteps", 0, "gmean", "yes"]
DUMP = """include in.smooth
compute fin all asph/atom
run 0 post no
write_dump all custom final.dump id x y z vx vy vz c_fin[1] c_fin[2] c_fin[3] c_fin[5] &
  c_fin[6] c_fin[9] c_fin[10] c_fin[11] c_fin[12] c_fin[13] c_fin[14] c_fin[15] &
  c_fin[16] c_fin[17] modify sort id format float %.17g
"""


def short_run(workdir, exe, nranks):
    os.makedirs(workdir, exist_ok=True)
    with open(os.path.join(workdir, "in.compare"), "w") as f:
        f.write(DUMP)
    log = run_smooth_example(workdir, args=SHORT, np=nranks, inp="in.compare",
                             log="log.compare", exe=exe)
    return log, np.loadtxt(os.path.join(workdir, "final.dump"), skiprows=9)


@pytest.mark.parametrize("nranks", [1, 2])
def test_smooth_example_agrees_with_the_plugin_build(nranks, tmp_path):
    if not PLUGIN_LMP_ASPH:
        pytest.fail("ASPHTRIBO_PLUGIN_LMP_ASPH (lmp_asph of the same LAMMPS version) not set")
    from asphtribo_tools.analysis import read_log
    log_in, dump_in = short_run(str(tmp_path / "in-lammps"), LMP_ASPH, nranks)
    log_pl, dump_pl = short_run(str(tmp_path / "plugin"), PLUGIN_LMP_ASPH, nranks)
    t_in, t_pl = read_log(log_in), read_log(log_pl)
    assert len(t_in) >= 3 and max(len(t["data"]) for t in t_in) >= 5, "run too short: " + log_in
    # the report: the largest difference of the thermo values and of the particles
    worst = 0.0
    for a, b in zip(t_in, t_pl):
        cols = [k for k, c in enumerate(b["columns"]) if "CPU" not in c]
        scale = np.maximum(np.abs(b["data"][:, cols]).max(axis=0), 1e-300)
        worst = max(worst, (np.abs(a["data"][:, cols] - b["data"][:, cols]) / scale).max())
    scale = np.maximum(np.abs(dump_pl).max(axis=0), 1e-300)
    dworst = (np.abs(dump_in - dump_pl) / scale).max()
    print("%d ranks: largest difference / column scale: thermo %.3g, particles %.3g"
          % (nranks, worst, dworst))
    assert_thermo_close(t_in, t_pl, rtol=RTOL)
    assert dump_in.shape == dump_pl.shape and dump_in.shape[0] == 832
    assert (dump_in[:, 0] == dump_pl[:, 0]).all()
    assert dworst <= RTOL, dworst
    # the particles moved: a test that compared two unchanged lattices would pass anyway
    assert np.abs(dump_in[:, 4:7]).max() > 1.0
