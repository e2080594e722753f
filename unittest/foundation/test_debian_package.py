"""The Debian package (cmake/Package.cmake): cpack makes asphtribo_<version>_<arch>.deb
with its lammps dependencies pinned to the installed version; `apt-get install` of it
gives, in a shell without any of the package's variables, lmp_asph running the README's
first input (the installed material file found), `import asphtribo` in Debian's python3
and the tools on PATH; `apt-get purge` leaves none of its files behind.

Installs system-wide: runs as root only, alone (RUN_SERIAL in unittest/CMakeLists.txt),
purges the package whatever happens, and leaves alone an asphtribo that was installed
before it. In a build whose prefix is not /usr it checks only that cpack refuses."""

import os
import re
import shutil
import subprocess

import pytest

from asph_testutil import BUILD, LMP_ASPH, SOURCE, run_lmp

CPACK_CONFIG = os.path.join(BUILD, "CPackConfig.cmake")
PYDIR = "/usr/lib/python3/dist-packages"
TOOLS = ("asph-build", "asph-analyze", "asph-plot", "asph-sweep", "asph-figures")


def cache(name):
    with open(os.path.join(BUILD, "CMakeCache.txt")) as f:
        m = re.search(r"^%s:[A-Z]+=(.*)$" % re.escape(name), f.read(), re.M)
    return m.group(1) if m else ""


def out(*cmd, **kw):
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert p.returncode == 0, "%s failed:\n%s%s" % (" ".join(cmd), p.stdout, p.stderr)
    return p.stdout


def installed(name):
    p = subprocess.run(["dpkg-query", "-W", "-f=${Status}", name], capture_output=True, text=True)
    return p.returncode == 0 and "installed" in p.stdout.split()[-1:]


def debian_lammps():
    """(package, version) of the Debian package holding the liblammps lmp_asph runs with,
    or None."""
    m = re.search(r"liblammps\.so\S* => (\S+)", out("ldd", LMP_ASPH))
    if not m or not shutil.which("dpkg-query"):
        return None
    p = subprocess.run(["dpkg-query", "-S", os.path.realpath(m.group(1))], capture_output=True,
                       text=True)
    if p.returncode != 0:
        return None
    pkg = p.stdout.split(":")[0]
    return pkg, out("dpkg-query", "-W", "-f=${Version}", pkg)


LAMMPS_PKG = debian_lammps()
pytestmark = pytest.mark.skipif(LAMMPS_PKG is None,
                                reason="lmp_asph does not run with a Debian package's liblammps")


def cpack(dest, *args):
    return subprocess.run(["cpack", "-G", "DEB", "--config", CPACK_CONFIG, "-B", str(dest), *args],
                          capture_output=True, text=True, timeout=600)


def test_the_build_can_make_the_package():
    # a build against Debian's lammps always has the package target
    assert os.path.isfile(CPACK_CONFIG), "no CPackConfig.cmake in " + BUILD


def test_cpack_refuses_a_prefix_other_than_usr(tmp_path):
    prefix = cache("CMAKE_INSTALL_PREFIX")
    if prefix == "/usr":    # as if configured with the default prefix
        prefix = "/usr/local"
        p = cpack(tmp_path, "-D", "CPACK_ASPHTRIBO_PREFIX=" + prefix)
    else:
        p = cpack(tmp_path)
    assert p.returncode != 0, p.stdout + p.stderr
    said = " ".join((p.stdout + p.stderr).split())    # CMake wraps the message's lines
    assert "this build installs into '%s'; a Debian package needs /usr: configure with " \
        "-DCMAKE_INSTALL_PREFIX=/usr" % prefix in said, p.stdout + p.stderr
    assert not [f for f in os.listdir(tmp_path) if f.endswith(".deb")]


def test_cpack_refuses_a_python_folder_python3_does_not_search(tmp_path):
    if cache("CMAKE_INSTALL_PREFIX") != "/usr":
        pytest.skip("cpack refuses this build's prefix first")
    # CMAKE_INSTALL_LIBDIR's dist-packages, the old default: lib/x86_64-linux-gnu under /usr
    bad = "/usr/%s/python3/dist-packages" % cache("CMAKE_INSTALL_LIBDIR")
    p = cpack(tmp_path, "-D", "CPACK_ASPHTRIBO_PYDIR=" + bad)
    said = " ".join((p.stdout + p.stderr).split())
    assert p.returncode != 0 and "the Python modules would go to %s, where /usr/bin/python3 " \
        "does not look" % bad in said, p.stdout + p.stderr
    assert not [f for f in os.listdir(tmp_path) if f.endswith(".deb")]


def first_input():
    """The README's first input and the thermo rows it says it prints."""
    with open(os.path.join(SOURCE, "README.md")) as f:
        text = f.read()
    m = re.search(r"^## A first input\n(.*?)(?=^## )", text, re.M | re.S)
    assert m, "README.md has no section '## A first input'"
    section = m.group(1)
    blocks = re.findall(r"((?:^(?:    .*)?\n)+)", section, re.M)
    blocks = ["\n".join(l[4:] for l in b.splitlines()).strip() + "\n" for b in blocks if b.strip()]
    script = blocks[0]
    assert "pair_style" in script and "run" in script, script
    shown = next(b for b in blocks if re.search(r"^Step ", b, re.M))
    return script, thermo(shown)


def thermo(text):
    """{step: [values]} of the thermo rows after the (first) Step header."""
    rows, on = {}, False
    for line in text.splitlines():
        words = line.split()
        if words[:1] == ["Step"]:
            on = True
        elif on:
            try:
                vals = [float(w) for w in words]
            except ValueError:
                break
            if vals:
                rows[int(vals[0])] = vals[1:]
    return rows


def bare(home, cmd, hide=()):
    """cmd in `env -i PATH=/usr/bin:/bin HOME=home`; the folders in `hide` covered by
    an empty one (a private mount namespace), so that nothing is found there."""
    shell = "exec env -i PATH=/usr/bin:/bin HOME=%s LANG=C.UTF-8 %s" % (home, cmd)
    if hide:
        empty = os.path.join(home, "empty")
        os.makedirs(empty, exist_ok=True)
        shell = " && ".join(["mount --bind %s %s" % (empty, d) for d in hide] + [shell])
        argv = ["unshare", "--mount", "--propagation", "private", "sh", "-c", shell]
    else:
        argv = ["sh", "-c", shell]
    p = subprocess.run(argv, capture_output=True, text=True, cwd=home, timeout=600)
    p.out = p.stdout + p.stderr
    return p


def can_hide(tmp):
    os.makedirs(os.path.join(tmp, "e"), exist_ok=True)
    return subprocess.run(["unshare", "--mount", "--propagation", "private", "sh", "-c",
                           "mount --bind %s %s" % (os.path.join(tmp, "e"), SOURCE)],
                          capture_output=True).returncode == 0


PY_CHECK = r"""
from lammps import lammps
import asphtribo
print("module", asphtribo.__file__, asphtribo.__version__)
print("plugin", asphtribo.plugin_path())
lmp = asphtribo.load(lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"]))
block = '''units micro
atom_style asph
atom_modify map array
comm_modify vel yes
lattice sc 0.7374
region box block 0 4 0 4 0 4
create_box 1 box
create_atoms 1 box
mass 1 1.061
asph_shape all 0.5 0.5 0.5 0 0 0 rho 2.648 u 0
pair_style asph file SiO2_alpha.asph
pair_coeff 1 1 7.0
run 0'''
lmp.commands_string(block)
print("natoms", lmp.get_natoms())
lmp.command("clear")
lmp.commands_string(block)
print("after clear natoms", lmp.get_natoms())
"""


def test_install_run_and_purge(tmp_path):
    if os.geteuid() != 0 or not shutil.which("apt-get"):
        pytest.skip("installs a .deb system-wide: root and apt-get only")
    if cache("CMAKE_INSTALL_PREFIX") != "/usr":
        pytest.skip("this build installs into %s; the package needs a build configured with "
                    "-DCMAKE_INSTALL_PREFIX=/usr" % cache("CMAKE_INSTALL_PREFIX"))
    if installed("asphtribo"):
        pytest.skip("asphtribo is installed on this machine; the test would remove it")
    version = cache("CMAKE_PROJECT_VERSION")
    arch = out("dpkg", "--print-architecture").strip()
    pkg, pinned = LAMMPS_PKG

    # the .deb: its name, fields and files
    p = cpack(tmp_path / "pkg")
    assert p.returncode == 0, p.stdout + p.stderr
    deb = str(tmp_path / "pkg" / ("asphtribo_%s_%s.deb" % (version, arch)))
    assert os.path.isfile(deb), os.listdir(tmp_path / "pkg")
    fields = {k: out("dpkg-deb", "-f", deb, k).strip() for k in
              ("Package", "Version", "Architecture", "Depends", "Recommends")}
    assert (fields["Package"], fields["Version"], fields["Architecture"]) == \
        ("asphtribo", version, arch), fields
    depends = [d.strip() for d in fields["Depends"].split(",")]
    for d in ("%s (= %s)" % (pkg, pinned), "python3-lammps (= %s)" % pinned, "mpi-default-bin",
              "python3-numpy"):
        assert d in depends, fields["Depends"]
    # the shared libraries' packages, from dpkg-shlibdeps (lmp_asph links Open MPI)
    assert any(d.startswith("libopenmpi3") for d in depends), fields["Depends"]
    assert "python3-matplotlib" in fields["Recommends"]
    files = [l.split(None, 5)[5].lstrip(".").split(" -> ")[0].rstrip("/") or "/"
             for l in out("dpkg-deb", "-c", deb).splitlines()]
    assert all(f == "/" or f == "/usr" or f.startswith("/usr/") for f in files), files
    libdir = cache("CMAKE_INSTALL_LIBDIR")
    for f in ["/usr/bin/lmp_asph", "/usr/%s/asphtribo/asphtriboplugin.so" % libdir,
              PYDIR + "/asphtribo/__init__.py", PYDIR + "/asphtribo/_config.py",
              PYDIR + "/asphtribo_tools/analysis.py",
              "/usr/share/asphtribo/potentials/SiO2_alpha.asph",
              "/usr/share/doc/asphtribo/README.md", "/usr/share/doc/asphtribo/copyright",
              "/usr/share/doc/asphtribo/doc/pair_asph.md",
              "/usr/share/asphtribo/examples/smooth/in.smooth"] + ["/usr/bin/" + t for t in TOOLS]:
        assert f in files, f
    assert not [f for f in files if "asphtribo-env.sh" in f or "__pycache__" in f]
    there_before = {f for f in files if os.path.lexists(f)}

    # apt-get and the package's scripts without the tests' PYTHONPATH and MPI variables
    env = {"PATH": "/usr/sbin:/usr/bin:/sbin:/bin", "HOME": str(tmp_path),
           "DEBIAN_FRONTEND": "noninteractive", "LANG": "C.UTF-8"}
    home = str(tmp_path / "home")
    os.makedirs(home)
    listed = files
    try:
        p = subprocess.run(["apt-get", "install", "-y", "-q", "--no-install-recommends", deb],
                           capture_output=True, text=True, env=env, timeout=600)
        assert p.returncode == 0, p.stdout + p.stderr
        listed = out("dpkg", "-L", "asphtribo").split()
        assert set(files) - {"/"} <= set(listed), set(files) - set(listed)

        # nothing of the source or build tree: their material file and modules hidden
        hide = (os.path.join(SOURCE, "potentials"), BUILD) if can_hide(home) else ()
        script, shown = first_input()
        with open(os.path.join(home, "in.first"), "w") as f:
            f.write(script)
        q = bare(home, "lmp_asph -in in.first", hide)
        assert q.returncode == 0, q.out[-3000:]
        assert "ASPH-TRIBO %s loaded" % version in q.out, q.out[-3000:]
        got = thermo(q.stdout)
        assert shown and set(shown) <= set(got), (shown, got)
        for step, vals in shown.items():
            assert len(vals) == len(got[step]) and all(
                abs(a - b) <= 1e-7 * abs(a) + 1e-12 for a, b in zip(vals, got[step])), \
                (step, vals, got[step])
        # the same numbers, to the last digit printed, as the build tree's lmp_asph
        ref = run_lmp(script, cwd=str(tmp_path))
        assert ref.returncode == 0 and thermo(ref.stdout) == got, (thermo(ref.stdout), got)
        # and on 2 ranks, with the MPI runtime the package depends on
        q = bare(home, "mpirun --allow-run-as-root --oversubscribe -np 2 lmp_asph -in in.first",
                 hide)
        grid = re.search(r"(\d+) by (\d+) by (\d+) MPI processor grid", q.out)
        assert q.returncode == 0 and grid and \
            int(grid[1]) * int(grid[2]) * int(grid[3]) == 2, q.out[-3000:]
        two = thermo(q.stdout)
        assert set(two) == set(got) and all(abs(a - b) <= 1e-7 * abs(a) + 1e-12 for step in got
                                            for a, b in zip(got[step], two[step])), (got, two)
        if not hide:
            # no namespace to hide the source tree in: the path compiled in at least
            assert b"/usr/share/asphtribo/potentials" in open("/usr/bin/lmp_asph", "rb").read()

        py = os.path.join(home, "check.py")
        with open(py, "w") as f:
            f.write(PY_CHECK)
        q = bare(home, "/usr/bin/python3 " + py, hide)
        assert q.returncode == 0, q.out[-3000:]
        assert "module %s/asphtribo/__init__.py %s" % (PYDIR, version) in q.out, q.out
        assert "plugin /usr/%s/asphtribo/asphtriboplugin.so" % libdir in q.out, q.out
        assert re.search(r"^natoms 64$", q.stdout, re.M), q.out
        assert "after clear natoms 64" in q.out, q.out

        q = bare(home, "sh -c 'for t in lmp_asph %s; do command -v $t; done; "
                 "asph-analyze --version'" % " ".join(TOOLS))
        assert q.returncode == 0, q.out
        lines = q.stdout.splitlines()
        assert lines[:6] == ["/usr/bin/" + t for t in ("lmp_asph",) + TOOLS], q.out
        assert lines[6] == "asph-analyze %s (ASPH-TRIBO)" % version, q.out
        # an installed example's reference log, read by the installed tool
        ex = "/usr/share/asphtribo/examples/smooth"
        log = sorted(f for f in os.listdir(ex) if re.match(r"log\..*smooth\.g\+\+\.2$", f))[-1]
        q = bare(home, "asph-analyze friction %s/%s --skip-fraction 0.2" % (ex, log))
        assert q.returncode == 0 and re.search(r"^mu \(c_fric\[3\]\): mean ", q.stdout, re.M), q.out
        here = os.path.join(SOURCE, "examples", "smooth")
        src = subprocess.run(["/usr/bin/python3", os.path.join(SOURCE, "tools", "asph-analyze"),
                              "friction", os.path.join(here, log), "--skip-fraction", "0.2"],
                             capture_output=True, text=True)
        assert src.returncode == 0 and src.stdout.replace(here, ex) == q.stdout, \
            (src.stdout, q.stdout)
    finally:
        r = subprocess.run(["apt-get", "purge", "-y", "-q", "asphtribo"], capture_output=True,
                           text=True, env=env, timeout=600)
        shutil.rmtree(tmp_path / "pkg", ignore_errors=True)    # the staged tree and the .deb
    assert r.returncode == 0, r.stdout + r.stderr
    assert not installed("asphtribo")
    left = [f for f in listed if f not in there_before and os.path.lexists(f)]
    assert not left, left
