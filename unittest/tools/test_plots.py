"""asph-plot: each figure is a PNG of the asked size with the data drawn in it."""

import os
import struct
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
if TOOLS not in sys.path:
    sys.path.insert(0, TOOLS)

from asphtribo_tools import plots as P  # noqa: E402

PY = "/usr/bin/python3"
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
