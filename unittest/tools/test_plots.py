"""asph-plot: each figure is a PNG of the asked size with the data drawn in it."""

import os
import struct
import subprocess
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
if TOOLS not in sys.path:
    sys.path.insert(0, TOOLS)

from asphtribo_tools import plots as P  # noqa: E402

from asph_testutil import PYTHON as PY  # noqa: E402
C0 = (0x1F, 0x77, 0xB4)          # matplotlib's first line colour


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n" and head[12:16] == b"IHDR"
    return struct.unpack(">II", head[16:24])


def check_png(path, size=(800, 600)):
    assert os.path.getsize(path) > 5000
    assert png_size(path) == size
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    img = (mpimg.imread(path)[:, :, :3] * 255).round().astype(int)
    assert img.shape[:2] == (size[1], size[0])
    nonwhite = np.any(img < 250, axis=2).mean()
    assert 0.01 < nonwhite < 0.6                         # drawn, not a blank or a blob
    near_c0 = np.all(np.abs(img - np.array(C0)) < 30, axis=2).sum()
    assert near_c0 > 200                                  # the first data series is there
    return img


def friction_log(path, n=900, f0=1400.0):
    t = np.arange(n) * 1e-3
    ff = f0 + 200 * np.sin(2 * np.pi * t / 0.05)
    fn = 1e4 + 50 * np.cos(2 * np.pi * t / 0.05)
    lines = ["Step Time v_ffri v_fnor v_mu"]
    lines += ["%d %.6g %.8g %.8g %.8g" % (i, a, b, c, b / c)
              for i, (a, b, c) in enumerate(zip(t, ff, fn))]
    with open(path, "w") as f:
        f.write("LAMMPS (29 Sep 2021)\n" + "\n".join(lines) + "\nLoop time of 1 on 1 procs\n")


def sweep_csv(path, var, xs, ys):
    with open(path, "w") as f:
        f.write("point,%s,status,mu_mean,elapsed_s,log,error\n" % var)
        for k, (x, y) in enumerate(zip(xs, ys)):
            f.write("%d,%s,ok,%r,1.0,log,\n" % (k + 1, x, y))


def test_friction_plot(tmp_path):
    a, b = str(tmp_path / "log.a"), str(tmp_path / "log.b")
    friction_log(a)
    friction_log(b, f0=1300.0)
    out = P.friction_plot([a, b], str(tmp_path / "friction.png"), labels=["a", "b"])
    check_png(out)


def test_xy_plots_cli(tmp_path):
    loads = [5000, 10000, 20000, 40000, 80000]
    sweep_csv(str(tmp_path / "load.csv"), "load", loads,
              [0.1382 - 5.2e-8 * L for L in loads])
    sweep_csv(str(tmp_path / "wl.csv"), "N_wl", [20, 40, 60, 80],
              [0.58, 0.575, 0.581, 0.579])
    sweep_csv(str(tmp_path / "am.csv"), "N_am", [1, 3, 5, 7, 9],
              [0.163 + 0.14 * n for n in [1, 3, 5, 7, 9]])
    for cmd, f, extra in (("load", "load.csv", ["--xscale", "1e-3", "--xlabel", "load (uN)"]),
                          ("wavelength", "wl.csv", []), ("amplitude", "am.csv", [])):
        png = str(tmp_path / (cmd + ".png"))
        p = subprocess.run([PY, os.path.join(TOOLS, "asph-plot"), cmd, str(tmp_path / f),
                            "-o", png, "--size", "6x4", "--dpi", "120", *extra],
                           capture_output=True, text=True)
        assert p.returncode == 0, p.stderr
        check_png(png, (720, 480))


def test_gtensor_plot(tmp_path):
    t = np.linspace(0, 0.8, 200)
    names = ["v_G%d%d" % (i, j) for i in (1, 2, 3) for j in (1, 2, 3)]
    g0 = {"v_G11": 0.2, "v_G22": 0.2, "v_G33": 0.05}
    with open(tmp_path / "g.csv", "w") as f:
        f.write("Time," + ",".join(names) + "\n")
        for tt in t:
            f.write("%g," % tt + ",".join("%g" % (g0.get(n, 0.0) + 1e-4 * (k + 1) *
                                                  np.sin(20 * tt + k))
                                          for k, n in enumerate(names)) + "\n")
    from asphtribo_tools import analysis
    assert P.g_columns(analysis.load_series(str(tmp_path / "g.csv"))) == names
    check_png(P.gtensor_plot(str(tmp_path / "g.csv"), str(tmp_path / "g.png")))
    p = subprocess.run([PY, os.path.join(TOOLS, "asph-plot"), "gtensor",
                        str(tmp_path / "g.csv"), "-o", str(tmp_path / "g2.png"),
                        "--relative", "--columns", "v_G11", "v_G33"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    check_png(str(tmp_path / "g2.png"))
    p = subprocess.run([PY, os.path.join(TOOLS, "asph-plot"), "gtensor",
                        str(tmp_path / "load.csv"), "-o", str(tmp_path / "x.png")],
                       capture_output=True, text=True)
    assert p.returncode == 2


def test_help():
    p = subprocess.run([PY, os.path.join(TOOLS, "asph-plot"), "--help"],
                       capture_output=True, text=True)
    assert p.returncode == 0 and "gtensor" in p.stdout and "amplitude" in p.stdout


# ---- asph-plot particles: a dump's ellipsoids

from asphtribo_tools import particles as PT  # noqa: E402

# (type, position, radii along the body axes, quaternion X Y Z W, its rotation matrix)
S2 = np.sqrt(0.5)
KNOWN = [
    (1, (0, 0, 0), (1.0, 2.0, 3.0), (0, 0, 0, 1), np.eye(3)),
    (2, (5, 0, 0), (1.0, 2.0, 3.0), (0, 0, S2, S2), np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]])),
    (1, (10, 0, 0), (1.0, 2.0, 3.0), (0, S2, 0, S2), np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]])),
    (2, (15, 0, 0), (0.5, 0.5, 4.0), (0.5, 0.5, 0.5, 0.5),          # 120 deg about (1,1,1)
     np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0]])),
]
# their shadows seen along y (view xz): (larger, smaller semi-axis, angle of the larger)
SHADOWS_XZ = [(3, 1, 90), (3, 2, 90), (3, 1, 0), (4, 0.5, 0)]


def write_dump(path, rows=KNOWN, steps=(0, 100, 200), cols="c_e"):
    names = " ".join("%s[%d]" % (cols, k) for k in range(24, 31))
    with open(path, "w") as f:
        for step in steps:
            f.write("ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ATOMS\n%d\n"
                    "ITEM: BOX BOUNDS pp pp ff\n-5 20\n-5 5\n-5 5\n"
                    "ITEM: ATOMS id type x y z vx %s\n" % (step, len(rows), names))
            for i, (t, x, r, q, _) in enumerate(rows):
                f.write("%d %d %g %g %g %g %s\n" % (i + 1, t, *x, 0.01 * step + i,
                                                   " ".join("%.17g" % v for v in r + q)))


def test_particles_parse_known_radii_and_orientations(tmp_path):
    """The dump's radii and quaternions become the known rotations (columns = body axes
    in the lab), and the shadows have the analytic semi-axes and angles; frames are
    picked by index (catches (w, x, y, z) order, a transposed rotation, diameters for
    radii, the first frame for the last)."""
    dump = str(tmp_path / "d.dump")
    write_dump(dump)
    fr = PT.read_dump(dump)
    assert fr["step"] == 200 and fr["natoms"] == 4 and PT.read_dump(dump, 0)["step"] == 0
    assert PT.read_dump(dump, -2)["step"] == 100
    pos, r, R = PT.ellipsoids(fr)
    for k, (_, x, rad, _, rot) in enumerate(KNOWN):
        np.testing.assert_allclose(pos[k], x)
        np.testing.assert_allclose(r[k], rad)
        np.testing.assert_allclose(R[k], rot, atol=1e-15)
    semi, angle = PT.shadows(r, R, "xz")
    for k, (a, b, ang) in enumerate(SHADOWS_XZ):
        np.testing.assert_allclose(semi[k], (a, b), atol=1e-12)
        assert abs(np.sin(np.radians(angle[k] - ang))) < 1e-12, (k, angle[k])
    # LAMMPS' own ellipsoid columns are diameters: halved
    assert PT.find_shape_columns(["shapex", "shapey", "shapez", "quati", "quatj", "quatk",
                                  "quatw"])[2] == 0.5
    with pytest.raises(PT.DumpError, match="frame 3 asked, the file has 3"):
        PT.read_dump(dump, 3)


def test_particles_cli_png_and_errors(tmp_path):
    dump = str(tmp_path / "d.dump")
    write_dump(dump)
    png = str(tmp_path / "sub" / "p.png")
    p = subprocess.run([PY, os.path.join(TOOLS, "asph-plot"), "particles", dump, "-o", png,
                        "--scale", "1"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "frame at step 200: 4 particles, radii x 1" in p.stdout
    check_png(png, (800, 400))
    # colour by a continuous column, another frame and view: a PNG as well
    p = subprocess.run([PY, os.path.join(TOOLS, "asph-plot"), "particles", dump, "-o",
                        str(tmp_path / "v.png"), "--color", "vx", "--frame", "0",
                        "--view", "xy"], capture_output=True, text=True)
    assert p.returncode == 0 and "step 0" in p.stdout, p.stderr
    assert os.path.getsize(str(tmp_path / "v.png")) > 5000
    (tmp_path / "plain.dump").write_text(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n"
        "0 1\nITEM: ATOMS id type x y z\n1 1 0 0 0\n")
    for args, msg in ((["--frame", "7"], "frame 7 asked"), (["--color", "c_x[2]"], "not a column"),
                      (["--scale", "0"], "'auto' or a number > 0")):
        p = subprocess.run([PY, os.path.join(TOOLS, "asph-plot"), "particles", dump, *args],
                           capture_output=True, text=True)
        assert p.returncode == 2 and msg in p.stderr and "Traceback" not in p.stderr, p.stderr
    p = subprocess.run([PY, os.path.join(TOOLS, "asph-plot"), "particles",
                        str(tmp_path / "plain.dump")], capture_output=True, text=True)
    assert p.returncode == 2 and "no ellipsoid columns" in p.stderr, p.stderr


LMP_ASPH = os.environ.get("ASPHTRIBO_LMP_ASPH", "")
LMP_ASPH = os.path.abspath(LMP_ASPH) if LMP_ASPH else ""


@pytest.mark.skipif(not LMP_ASPH or not os.path.exists(LMP_ASPH),
                    reason="ASPHTRIBO_LMP_ASPH (lmp_asph) not available")
def test_particles_of_a_lammps_dump_rebuild_G(tmp_path):
    """A LAMMPS dump of compute asph/atom (asph_shape with angles, scale 0.05): the
    ellipsoids read by asph-plot give back the dumped G, R diag(0.05/r) R^T = G to
    round-off, and the picture is drawn."""
    g9 = " ".join("c_a[%d]" % k for k in range(1, 10))
    ell = " ".join("c_a[%d]" % k for k in range(24, 31))
    script = f"""units micro
atom_style asph
lattice sc 1.0
region b block 0 3 0 3 0 2
create_box 1 b
create_atoms 1 box
mass 1 1.0
asph_shape all 0.2 0.1 0.05 30 -20 75
compute a all asph/atom scale 0.05
dump d all custom 1 {tmp_path}/shape.dump id type x y z {g9} {ell}
dump_modify d format float %.17g
run 0
"""
    (tmp_path / "in.shape").write_text(script)
    env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_"))}
    p = subprocess.run([LMP_ASPH, "-in", "in.shape", "-log", "none"], cwd=str(tmp_path),
                       capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    fr = PT.read_dump(str(tmp_path / "shape.dump"))
    pos, r, R = PT.ellipsoids(fr)
    assert len(pos) == 18
    G = fr["data"][:, [fr["columns"].index("c_a[%d]" % k) for k in range(1, 10)]]
    for k in range(len(pos)):
        back = R[k] @ np.diag(0.05 / r[k]) @ R[k].T
        np.testing.assert_allclose(back, G[k].reshape(3, 3), atol=1e-14)
    np.testing.assert_allclose(np.sort(r, axis=1), np.broadcast_to([0.25, 0.5, 1.0], (18, 3)),
                               rtol=1e-13)
    out, info = PT.particles_plot(str(tmp_path / "shape.dump"), str(tmp_path / "shape.png"))
    assert info["n"] == 18 and os.path.getsize(out) > 5000


@pytest.mark.skipif(not LMP_ASPH or not os.path.exists(LMP_ASPH),
                    reason="ASPHTRIBO_LMP_ASPH (lmp_asph) not available")
def test_example_dump_and_progress_switches(tmp_path):
    """examples/smooth with -var dump 2 -var progress yes (7 steps of the literal reading):
    a dump every 2 steps with the OVITO columns (radii 0.03/G_ii of the built kernels,
    unit quaternions), thermo ending v_done (100 t/slide) and CPULeft, the total printed
    before the run; and with the defaults no dump and no v_done."""
    from asph_testutil import run_smooth_example
    from asphtribo_tools.analysis import read_log
    log = run_smooth_example(str(tmp_path / "on"), ("reading", "literal", "slide", 0.002,
                                                    "rsteps", 0, "every", 1, "dump", 2,
                                                    "progress", "yes"))
    text = open(log).read()
    assert "sliding: to t = 0.002 us, V t = 0.1 um" in text
    t = read_log(log)[-1]
    assert t["columns"][-2:] == ["v_done", "CPULeft"]
    last = t["data"][-1]
    steps = int(last[t["columns"].index("Step")])
    assert last[-2] == pytest.approx(100 * last[t["columns"].index("Time")] / 0.002, rel=1e-8)
    dump = str(tmp_path / "on" / "smooth.dump")
    frames = [PT.read_dump(dump, k) for k in range(steps // 2 + 1)]
    assert [f["step"] for f in frames] == list(range(0, steps + 1, 2))
    with pytest.raises(PT.DumpError):
        PT.read_dump(dump, steps // 2 + 1)
    cols = frames[-1]["columns"]
    assert cols[:8] == ["id", "type", "x", "y", "z", "vx", "vy", "vz"]
    assert cols[8:15] == ["c_ell[%d]" % k for k in range(24, 31)]
    pos, r, R = PT.ellipsoids(frames[-1])
    assert len(pos) == 832
    np.testing.assert_allclose(r, np.broadcast_to([0.15, 0.15, 0.3], r.shape), rtol=1e-4)
    q = frames[-1]["data"][:, 11:15]
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-6)   # as printed
    off = run_smooth_example(str(tmp_path / "off"), ("reading", "literal", "slide", 0.001,
                                                     "rsteps", 0))
    assert read_log(off)[-1]["columns"][-2:] != ["v_done", "CPULeft"]
    assert read_log(off)[-1]["columns"][-1] == "CPULeft"
    assert not os.path.exists(str(tmp_path / "off" / "smooth.dump"))


def test_friction_plot_join_of_continued_logs(tmp_path):
    """--join draws a run and its continuation (rows from the restart's step on, Time
    from 0 there) as the one curve of the uninterrupted run."""
    whole = str(tmp_path / "log.whole")
    friction_log(whole)
    with open(whole) as f:
        lines = f.read().splitlines()
    head, rows = lines[:2], lines[2:-1]
    p1, p2 = str(tmp_path / "log.p1"), str(tmp_path / "log.p2")
    with open(p1, "w") as f:      # cut at step 500, continued from a restart at step 400
        f.write("\n".join(head + rows[:501]) + "\n")
    cont = []
    for r in rows[400:]:
        c = r.split()
        c[1] = "%.6g" % (float(c[1]) - 0.4)
        cont.append(" ".join(c))
    with open(p2, "w") as f:
        f.write("\n".join(head + cont) + "\nLoop time of 1 on 1 procs\n")
    one = P.friction_plot([whole], str(tmp_path / "whole.png"), labels=["run"])
    two = P.friction_plot([p1, p2], str(tmp_path / "joined.png"), labels=["run"], join=True)
    a, b = check_png(one), check_png(two)
    assert np.abs(a - b).max() <= 8 and (np.abs(a - b) > 0).mean() < 1e-3
    apart = check_png(P.friction_plot([p1, p2], str(tmp_path / "apart.png"),
                                      labels=["run", "run"]))
    assert (np.abs(a - apart) > 0).mean() > 1e-3      # not joined: two curves, another plot
