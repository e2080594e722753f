"""asph-build: lattice, counts, types, gap and sinusoid of the built systems, and the
data file read back by lmp_asph (counts per type, box, gap, x0 = x, rho, u)."""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
if TOOLS not in sys.path:
    sys.path.insert(0, TOOLS)

from asphtribo_tools import builder as B  # noqa: E402

from asph_testutil import PYTHON as PY  # noqa: E402
LMP = os.environ.get("ASPHTRIBO_LMP_ASPH", "")
C = 0.7373


def min_image(d, L):
    return d - L * np.round(d / L)


def assert_near_particles_in_contact_layers(s, sub, sl):
    """every particle within r_cut of the other body is in its body's contact layer
    (types 2 and 5); sub, sl: the substrate's and the slider's positions"""
    (xlo, xhi), (ylo, yhi), _ = s.box
    dx = min_image(sub[:, None, 0] - sl[None, :, 0], xhi - xlo)
    dy = min_image(sub[:, None, 1] - sl[None, :, 1], yhi - ylo)
    dz = sub[:, None, 2] - sl[None, :, 2]
    near = np.sqrt(dx ** 2 + dy ** 2 + dz ** 2) <= B.R_CUT + 1e-9
    t_sub, t_sl = s.types[s.types <= 3], s.types[s.types >= 4]
    assert near.any()
    assert np.all(t_sub[near.any(axis=1)] == 2)
    assert np.all(t_sl[near.any(axis=0)] == 5)

def test_cell_holds_one_particle_of_the_right_density():
    assert B.cell_volume() == pytest.approx(0.7374 * 0.7374 * 0.7373, rel=1e-12)
    assert B.MASS / B.cell_volume() == pytest.approx(2.648, rel=1e-3)   # 2.6465
    assert np.linalg.norm(B.L_B) == pytest.approx(0.8245, abs=1e-4)     # doc/model.md section 9, the lattice
    ang = math.degrees(math.acos(B.L_A @ B.L_B / 0.7374 / np.linalg.norm(B.L_B)))
    assert ang == pytest.approx(116.57, abs=0.01)


def test_smooth_counts_types_box_gap():
    s = B.build(slider=(6, 4, 3), substrate=(10, 8, 4))
    n_sub, n_sl = 10 * 8 * 4, 6 * 4 * 3
    assert s.info["counts"]["substrate"] == n_sub and s.info["counts"]["slider"] == n_sl
    assert [s.count(t) for t in range(1, 6)] == [10 * 8 * 2, 80, 80, 6 * 4 * 2, 24]
    (xlo, xhi), (ylo, yhi), (zlo, zhi) = s.box
    assert (xhi - xlo, yhi - ylo) == pytest.approx((10 * 0.7374, 8 * 0.7374), abs=1e-12)
    assert np.all((s.x[:, 0] > xlo) & (s.x[:, 0] < xhi) & (s.x[:, 1] > ylo)
                  & (s.x[:, 1] < yhi) & (s.x[:, 2] > zlo) & (s.x[:, 2] < zhi))
    sub, sl = s.x[s.types <= 3], s.x[s.types >= 4]
    assert sl[:, 2].min() - sub[:, 2].max() == pytest.approx(C, abs=1e-12)   # gap |l_c|
    # layers: fixed = lowest, contact = top of the substrate / bottom of the slider
    assert np.all(s.x[s.types == 3, 2] == sub[:, 2].min())
    assert np.all(s.x[s.types == 2, 2] == sub[:, 2].max())
    assert np.all(s.x[s.types == 5, 2] == sl[:, 2].min())
    assert np.unique(np.round(sub[:, 2] / C, 9)).tolist() == [0, 1, 2, 3]
    # every site is the first one plus integers of l_a, l_b, l_c (x modulo the box)
    d = s.x - s.x[0]
    j, k = d[:, 1] / B.L_B[1], d[:, 2] / B.L_C[2]
    i = (d[:, 0] - j * B.L_B[0]) / B.L_A[0]
    assert np.allclose([i, j, k], np.round([i, j, k]), atol=1e-9)
    # nearest neighbours in the substrate plane: |l_a| in a row, |l_b| to the next row
    lay = sub[np.isclose(sub[:, 2], 0)]
    dx = min_image(lay[:, None, 0] - lay[None, :, 0], xhi - xlo)
    dy = min_image(lay[:, None, 1] - lay[None, :, 1], yhi - ylo)
    r = np.sqrt(dx ** 2 + dy ** 2)
    r[r == 0] = np.inf
    assert r.min() == pytest.approx(0.7374, abs=1e-9)
    nn = np.sort(r, axis=1)[:, :6]
    assert np.allclose(nn[:, :2], 0.7374)
    assert np.allclose(nn[:, 2:6], np.linalg.norm(B.L_B), atol=1e-12)
    # slider centred over the substrate, each slider column above a substrate column
    assert np.mean(sl[:, 0]) == pytest.approx(np.mean(sub[:, 0]), abs=0.7374)
    assert np.mean(sl[:, 1]) == pytest.approx(np.mean(sub[:, 1]), abs=0.7374)
    top = {(round(x, 6), round(y, 6)) for x, y, _ in sub}
    assert all((round(x, 6), round(y, 6)) in top for x, y, _ in sl)


def test_paper_sizes_and_counts():
    sl, su = B.size_from_um(B.PAPER_SLIDER_UM), B.size_from_um(B.PAPER_SUBSTRATE_UM)
    assert (sl, su) == ((47, 30, 10), (108, 50, 10))
    s = B.build(sl, su)
    assert s.info["counts"]["slider"] == 14100 and s.info["counts"]["substrate"] == 54000
    cmp = B.paper_comparison(s)
    assert cmp["slider"]["paper"] == 9000 and cmp["substrate"]["paper"] == 40000
    # the extents of what is built are the paper's sizes in y and z
    x = s.x[s.types >= 4]
    assert np.ptp(x[:, 1]) == pytest.approx(21.3839, abs=2e-3)
    assert np.ptp(x[:, 2]) == pytest.approx(6.6356, abs=2e-3)
    text = B.report(s, compare_paper=True)
    assert "9000" in text and "40000" in text and "14100" in text


def test_gap_option_and_bad_setups():
    s = B.build((4, 4, 2), (6, 6, 3), gap=1.25)
    assert s.x[s.types >= 4, 2].min() - s.x[s.types <= 3, 2].max() == pytest.approx(1.25)
    with pytest.raises(B.BuildError, match="even"):
        B.build((4, 4, 2), (6, 7, 3))
    with pytest.raises(B.BuildError, match="larger than the substrate"):
        B.build((8, 4, 2), (6, 6, 3))
    with pytest.raises(B.BuildError, match="too thin"):
        B.build((4, 4, 3), (6, 20, 4), n_am=3, n_wl=10)
    with pytest.raises(B.BuildError, match="N_wl"):
        B.build((4, 4, 3), (6, 20, 8), n_am=3)


def _fit_sinusoid(y, z, lam):
    A = np.column_stack([np.ones_like(y), np.sin(2 * np.pi * y / lam),
                         np.cos(2 * np.pi * y / lam)])
    c, *_ = np.linalg.lstsq(A, z, rcond=None)
    return c, z - A @ c


@pytest.mark.parametrize("n_am,n_wl", [(3, 10), (2, 20)])
def test_sinusoidal_contact_amplitude_wavelength_and_contact_layers(n_am, n_wl):
    nys = 40
    s = B.build(slider=(6, 20, 5), substrate=(8, nys, 10), n_am=n_am, n_wl=n_wl)
    lam, amp = n_wl * 0.7374, n_am * C
    assert s.info["wavelength_um"] == pytest.approx(lam)
    assert s.info["amplitude_um"] == pytest.approx(amp)
    assert s.info["periodic_in_y"]
    sub, sl = s.x[s.types <= 3], s.x[s.types >= 4]
    ys = np.unique(np.round(sub[:, 1], 9))
    assert len(ys) == nys
    top = np.array([sub[np.isclose(sub[:, 1], y), 2].max() for y in ys])
    # the cut rule: the top site of each column is the highest layer below z_s(y)
    zs = (10 - 0.5) * C + amp * np.sin(2 * np.pi * ys / lam)
    assert np.all(top < zs) and np.all(top >= zs - C - 1e-9)
    # fitted profile: amplitude N_am |l_c| (to the layer quantisation), wavelength N_wl |l_b|
    (c0, cs, cc), res = _fit_sinusoid(ys, top, lam)
    assert math.hypot(cs, cc) == pytest.approx(amp, abs=0.3 * C)
    assert abs(cc) < 0.12 * C                                   # phase: sin, from y = 0
    assert np.sqrt(np.mean(res ** 2)) < 0.4 * C                  # quantisation only
    spec = np.abs(np.fft.rfft(top - top.mean()))
    assert np.argmax(spec) == nys // n_wl                        # cycles in the box
    # conformal contact: in every slider column the lowest slider site is |l_c| above
    # the substrate's top site
    for y in np.unique(np.round(sl[:, 1], 9)):
        zl = sl[np.isclose(sl[:, 1], y), 2].min()
        zt = sub[np.isclose(sub[:, 1], y), 2].max()
        assert zl - zt == pytest.approx(C, abs=1e-9)
    assert_near_particles_in_contact_layers(s, sub, sl)
    assert np.all(s.x[s.types == 3, 2] == 0.0)


def test_rough_substrate_only_gives_a_flat_slider_on_the_crests():
    s = B.build((6, 20, 4), (8, 40, 10), n_am=2, n_wl=20, rough="substrate")
    sub, sl = s.x[s.types <= 3], s.x[s.types >= 4]
    assert np.ptp(s.x[s.types == 5, 2]) == 0.0
    assert sl[:, 2].min() - sub[:, 2].max() == pytest.approx(C)
    assert s.count(4, 5) == 6 * 20 * 4


def _build_cli(tmp, *args):
    out = os.path.join(tmp, "sys.data")
    p = subprocess.run([PY, os.path.join(TOOLS, "asph-build"), "-o", out,
                        "--info", os.path.join(tmp, "info.json"), *args],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    with open(os.path.join(tmp, "info.json")) as f:
        return out, json.load(f), p.stdout


def test_cli_help_and_error(tmp_path):
    p = subprocess.run([PY, os.path.join(TOOLS, "asph-build"), "--help"],
                       capture_output=True, text=True)
    assert p.returncode == 0 and "substrate fixed bottom layer" in p.stdout
    p = subprocess.run([PY, os.path.join(TOOLS, "asph-build"), "-o",
                        str(tmp_path / "x.data"), "--substrate", "6", "7", "3",
                        "--slider", "2", "2", "2"], capture_output=True, text=True)
    assert p.returncode == 2 and "must be even" in p.stderr


def test_data_file_text(tmp_path):
    out, info, text = _build_cli(str(tmp_path), "--slider", "3", "2", "2",
                                 "--substrate", "4", "4", "2", "--u", "0.25")
    lines = open(out).read().splitlines()
    assert "44 atoms" in lines and "5 atom types" in lines
    i = lines.index("Atoms # asph")
    atoms = [l.split() for l in lines[i + 2:] if l.strip()]
    assert len(atoms) == 44 and all(len(a) == 10 for a in atoms)
    v = np.array(atoms, dtype=float)
    assert np.all(v[:, 2] == 2.648) and np.all(v[:, 3] == 0.25)
    assert np.array_equal(v[:, 4:7], v[:, 7:10])                 # x0 = x
    assert max(len(l) for l in lines) < 255                      # LAMMPS' line limit
    groups = open(os.path.join(str(tmp_path), "sys.groups")).read()
    assert "group substrate_fixed   type 3" in groups and "group slider            type 4 5" \
        in groups
    assert "counts: substrate 32, slider 12" in text


needs_lmp = pytest.mark.skipif(not (LMP and os.path.exists(LMP)),
                               reason="ASPHTRIBO_LMP_ASPH (lmp_asph) not available")


@needs_lmp
@pytest.mark.parametrize("boundary", ["p p f", "p p s"])
def test_lmp_asph_reads_the_data_file(tmp_path, boundary):
    from asph_testutil import run_lmp
    out, info, _ = _build_cli(str(tmp_path), "--slider", "8", "6", "3",
                              "--substrate", "14", "12", "4", "--u", "0.5")
    script = f"""units micro
atom_style asph
boundary {boundary}
read_data {out}
include {os.path.splitext(out)[0]}.groups
variable ztop equal bound(substrate,zmax)
variable zbot equal bound(slider,zmin)
compute pr all property/atom rho u
compute rs all reduce sum c_pr[1] c_pr[2]
thermo_style custom step c_rs[1] c_rs[2]
run 0
"""
    for g in ("substrate_bulk", "substrate_contact", "substrate_fixed", "slider_bulk",
              "slider_contact"):
        script += f'print "COUNT {g} $(count({g}))"\n'
    script += 'print "BOX $(lx:%.10g) $(ly:%.10g) $(xlo) $(ylo)"\n'
    script += 'print "GAP $(v_zbot-v_ztop:%.10g) RHOSUM $(c_rs[1]:%.10g) USUM $(c_rs[2]:%.10g)"\n'
    p = run_lmp(script, cwd=str(tmp_path))
    assert p.returncode == 0, p.out[-3000:]
    got = {}
    for line in p.stdout.splitlines():
        w = line.split()
        if w and w[0] in ("COUNT", "BOX", "GAP"):
            got[w[0] + (w[1] if w[0] == "COUNT" else "")] = w[1:]
    n_sub, n_sl = 14 * 12 * 4, 8 * 6 * 3
    assert int(got["COUNTsubstrate_bulk"][1]) == 14 * 12 * 2
    assert int(got["COUNTsubstrate_contact"][1]) == 14 * 12
    assert int(got["COUNTsubstrate_fixed"][1]) == 14 * 12
    assert int(got["COUNTslider_bulk"][1]) == 8 * 6 * 2
    assert int(got["COUNTslider_contact"][1]) == 8 * 6
    lx, ly, xlo, ylo = map(float, got["BOX"])
    assert (lx, ly, xlo, ylo) == pytest.approx((14 * 0.7374, 12 * 0.7374, 0, 0), abs=1e-9)
    assert float(got["GAP"][0]) == pytest.approx(C, abs=1e-9)
    assert float(got["GAP"][2]) == pytest.approx(2.648 * (n_sub + n_sl), rel=1e-9)
    assert float(got["GAP"][4]) == pytest.approx(0.5 * (n_sub + n_sl), rel=1e-9)


@needs_lmp
def test_x0_is_the_initial_position(tmp_path):
    from asph_testutil import run_python
    out, info, _ = _build_cli(str(tmp_path), "--slider", "6", "6", "3",
                              "--substrate", "10", "10", "6", "--n-am", "2", "--n-wl", "5")
    code = f"""
import numpy as np, asphtribo
lmp = asphtribo.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
lmp.commands_string('''units micro
atom_style asph
atom_modify map array
boundary p p f
read_data {out}''')
n = lmp.extract_global("nlocal")
x = lmp.numpy.extract_atom("x", nelem=n)
x0 = lmp.numpy.extract_atom("x0", nelem=n)
print("NATOMS", n, "MAXDIFF", float(np.abs(x - x0).max()))
"""
    p = run_python(code, cwd=str(tmp_path))
    assert p.returncode == 0, p.out[-3000:]
    w = [l.split() for l in p.stdout.splitlines() if l.startswith("NATOMS")][0]
    assert int(w[1]) == info["counts"]["total"] and float(w[3]) == 0.0


# ---- the wave along x (--wave-axis x): crests across the sliding direction ----------

def _columns(pos):
    """{(x, y) rounded: z values} of the sites in pos."""
    cols = {}
    for x, y, z in pos:
        cols.setdefault((round(x, 6), round(y, 6)), []).append(z)
    return cols


@pytest.mark.parametrize("n_am,n_wl", [(2, 8), (3, 16)])
def test_wave_along_x_follows_the_sinusoid_and_is_conformal(n_am, n_wl):
    nxs, nys, nzs, nzl = 16, 8, 6, 3
    s = B.build(slider=(8, 6, nzl), substrate=(nxs, nys, nzs), n_am=n_am, n_wl=n_wl,
                wave_axis="x")
    lam, amp = n_wl * 0.7374, n_am * C
    assert s.info["wave_axis"] == "x" and s.info["wavelength_um"] == pytest.approx(lam)
    assert s.info["mean_abs_slope"] == pytest.approx(4 * amp / lam)
    sub, sl = s.x[s.types <= 3], s.x[s.types >= 4]
    scol, lcol = _columns(sub), _columns(sl)
    assert len(scol) == nxs * nys                      # every substrate column is there
    xs = np.array([k[0] for k in scol])
    top = np.array([max(v) for v in scol.values()])
    # the cut rule: each column's top site is the highest layer below z_s(x)
    zs = (nzs - 0.5) * C + amp * np.sin(2 * np.pi * xs / lam)
    assert np.all(top < zs) and np.all(top >= zs - C - 1e-9)
    # the counts follow: a column holds its layers 0 .. top
    assert s.count(1, 2, 3) == int(np.sum(np.round(top / C) + 1))
    # a function of x only: columns at the same x in different rows have the same top
    for x in np.unique(xs):
        assert np.ptp(top[xs == x]) == 0.0
    # fitted along x: amplitude N_am |l_c| (to the quantisation), phase sin, from x = 0
    (c0, cs, cc), res = _fit_sinusoid(xs, top, lam)
    assert math.hypot(cs, cc) == pytest.approx(amp, abs=0.3 * C)
    assert abs(cc) < 0.15 * C and np.sqrt(np.mean(res ** 2)) < 0.4 * C
    # conformal: the slider's lowest site is |l_c| above the substrate's top in every
    # slider column; its top is flat, and it is nzl layers thick where thinnest
    assert len(lcol) == 8 * 6
    for key, zl in lcol.items():
        assert min(zl) - max(scol[key]) == pytest.approx(C, abs=1e-9)
    assert np.ptp([max(v) for v in lcol.values()]) == 0.0
    assert min(len(v) for v in lcol.values()) == nzl
    assert s.count(4, 5) == sum(len(v) for v in lcol.values())
    assert_near_particles_in_contact_layers(s, sub, sl)


def test_wave_axis_x_periodicity_and_the_default_y(tmp_path):
    # the box must hold whole wavelengths along x
    with pytest.raises(B.BuildError, match="periodic"):
        B.build((4, 4, 3), (16, 8, 6), n_am=1, n_wl=6, wave_axis="x")
    with pytest.raises(B.BuildError, match="wave axis"):
        B.build((4, 4, 3), (16, 8, 6), n_am=1, n_wl=8, wave_axis="z")
    # smooth: the axis does not matter; y is the default
    a = B.build((4, 4, 3), (8, 8, 4), wave_axis="x")
    b = B.build((4, 4, 3), (8, 8, 4))
    assert np.array_equal(a.x, b.x) and np.array_equal(a.types, b.types)
    c = B.build((4, 4, 3), (8, 8, 6), n_am=2, n_wl=8, wave_axis="y")
    d = B.build((4, 4, 3), (8, 8, 6), n_am=2, n_wl=8)
    assert np.array_equal(c.x, d.x) and np.array_equal(c.types, d.types)
    p = subprocess.run([PY, os.path.join(TOOLS, "asph-build"), "-o",
                        str(tmp_path / "x.data"),
                        "--substrate", "16", "8", "6", "--slider", "4", "4", "3",
                        "--n-am", "1", "--n-wl", "6", "--wave-axis", "x"],
                       capture_output=True, text=True)
    assert p.returncode == 2
    err = p.stderr.strip().splitlines()
    assert len(err) == 1 and "periodic" in err[0] and "N_wl = 6" in err[0]
    assert not (tmp_path / "x.data").exists()


# ---- the two contact layers: surface (types 2, 5) and band -------------------------

def _per_column(x):
    return len(np.unique(np.round(x[:, :2], 6), axis=0))


def test_smooth_contact_band_is_the_surface_layer():
    """A flat contact: the band the interface spans is the facing layer of each body,
    one particle per column, the same atoms as types 5 and 2."""
    s = B.build(slider=(8, 8, 4), substrate=(16, 12, 3))
    assert np.array_equal(s.band["slider"], s.types == 5)
    assert np.array_equal(s.band["substrate"], s.types == 2)
    cc = s.info["contact_counts"]
    assert cc["slider"] == {"surface": 64, "band": 64, "columns": 64}
    assert cc["substrate"] == {"surface": 192, "band": 192, "columns": 192}
    assert s.info["warnings"] == []


@pytest.mark.parametrize("n_am,nz,band", [(0, 5, 64), (1, 5, 128), (2, 5, 192), (3, 5, 256),
                                          (4, 6, 320)])
def test_conformal_wave_band_holds_one_plus_n_am_particles_per_column(n_am, nz, band):
    """The shipped N_wl = 12 files (slider 8 x 8 over 12 rows): the band is (1 + N_am)
    slider particles per column, every slider particle lower than the substrate's highest
    + |l_c|, and it contains the surface layer."""
    s = B.build(slider=(8, 8, 4), substrate=(16, 12, nz), n_am=n_am, n_wl=12)
    sl = s.types >= 4
    sub = (s.types == 1) | (s.types == 2)
    assert s.band["slider"].sum() == band == (1 + n_am) * _per_column(s.x[sl])
    z = s.x[:, 2]
    top, bot = z[sub].max(), z[sl].min()
    assert np.all(z[s.band["slider"]] < top + C + 1e-9)
    assert np.all(z[sl & ~s.band["slider"]] > top + C + 1e-9)
    assert np.all(z[s.band["substrate"]] > bot - C - 1e-9)
    assert np.all(z[sub & ~s.band["substrate"]] < bot - C - 1e-9)
    assert not s.band["substrate"][s.types == 3].any()           # the fixed layer: never
    assert np.all(s.band["slider"][s.types == 5]) and np.all(s.band["substrate"][s.types == 2])
    assert s.info["contact_counts"]["slider"]["band"] == band
    assert s.info["warnings"] == []


def test_short_wavelength_warns_and_carries_a_smaller_band(tmp_path):
    """N_wl = 4 rows sample sin at +-45 deg: a 3-layer amplitude is quantised to 2
    layers, so the band holds 3, not 4, particles per column; the builder says so."""
    s = B.build(slider=(8, 8, 4), substrate=(16, 12, 5), n_am=3, n_wl=4)
    assert s.info["wave_layers"] == 2.0 and s.band["slider"].sum() == 3 * 64
    assert len(s.info["warnings"]) == 1 and "too short" in s.info["warnings"][0]
    assert B.build((8, 8, 4), (16, 12, 5), n_am=3, n_wl=6).info["warnings"] == []
    out = str(tmp_path / "w4.data")
    p = subprocess.run([PY, os.path.join(TOOLS, "asph-build"), "-o", out, "--slider", "8",
                        "8", "4", "--substrate", "16", "12", "5", "--n-am", "3",
                        "--n-wl", "4"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0
    assert "WARNING" in p.stderr and "too short" in p.stderr
    assert "WARNING" in p.stdout and "slider 192 / 192" in p.stdout


def _group_ids(text, name):
    ids = set()
    for line in text.splitlines():
        w = line.split()
        if w[:3] == ["group", name, "id"]:
            for r in w[3:]:
                a, _, b = r.partition(":")
                ids.update(range(int(a), int(b or a) + 1))
    return ids


def test_groups_file_names_both_layers_by_compact_id_ranges(tmp_path):
    s = B.build(slider=(8, 8, 4), substrate=(16, 12, 5), n_am=3, n_wl=12)
    path = str(tmp_path / "s.groups")
    B.write_groups(path, "s.data", s, per_line=3)
    text = open(path).read()
    assert "group slider_contact_surface type 5" in text
    assert "group substrate_contact_surface type 2" in text
    assert "group slider_contact    type 5" in text                 # as before
    for body in ("slider", "substrate"):
        want = set((np.flatnonzero(s.band[body]) + 1).tolist())
        assert _group_ids(text, body + "_contact_band") == want
    # one ID range per row at most (the band is the bottom / top layers of each row)
    nr = sum(len(l.split()) - 3 for l in text.splitlines()
             if l.startswith("group slider_contact_band id"))
    assert nr <= 8
    assert B.id_ranges([True, True, False, True, False, False, True]) == [(1, 2), (4, 4),
                                                                        (7, 7)]
    assert B.id_ranges([False, False]) == []


def _slide_groups_script(data, layer):
    common = os.path.join(os.path.dirname(os.path.dirname(HERE)), "examples", "common")
    return f"""variable data index {data}
units micro
atom_style asph
boundary p p f
read_data {data}.data
include {data}.groups
include {common}/layer-{layer}.in
print "COUNT $(count(slider_contact)) $(count(substrate_contact)) $(count(contact))"
"""


@needs_lmp
def test_in_slide_layer_switch_picks_the_groups(tmp_path):
    """examples/common's layer-band.in turns slider_contact / substrate_contact into the
    band; layer-surface.in keeps types 5 / 2; an old groups file gives a clear error."""
    from asph_testutil import run_lmp
    _build_cli(str(tmp_path), "--slider", "8", "8", "4", "--substrate", "16", "12", "5",
               "--n-am", "2", "--n-wl", "12")
    data = os.path.join(str(tmp_path), "sys")
    got = {}
    for layer in ("surface", "band"):
        p = run_lmp(_slide_groups_script(data, layer), cwd=str(tmp_path))
        assert p.returncode == 0, p.out[-3000:]
        got[layer] = [int(v) for l in p.stdout.splitlines() if l.startswith("COUNT")
                      for v in l.split()[1:]]
    assert got["surface"] == [104, 320, 424]
    assert got["band"] == [192, 576, 768]
    # a groups file as the previous builder wrote it (by type only)
    B.write_groups(data + ".groups", "sys.data")
    p = run_lmp(_slide_groups_script(data, "band"), cwd=str(tmp_path))
    assert p.returncode != 0
    assert "layer band" in p.out and "slider_contact_band" in p.out and "rebuild" in p.out
