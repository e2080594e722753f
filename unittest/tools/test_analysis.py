"""asph-analyze on series with known answers: log parsing, steady-state mean/min/max,
sliding distance, stick/slip of a sawtooth (ratio 2.0), linear fits (slope, intercept,
r^2, the N_am -> 0 extrapolation), and a real LAMMPS log of a known sawtooth."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
if TOOLS not in sys.path:
    sys.path.insert(0, TOOLS)

from asphtribo_tools import analysis as A  # noqa: E402

from asph_testutil import PYTHON as PY  # noqa: E402
LMP = os.environ.get("ASPHTRIBO_LMP_ASPH", "")

LOG = """LAMMPS (29 Sep 2021 - Update 2)
units micro
Per MPI rank memory allocation (min/avg/max) = 3.1 | 3.1 | 3.1 Mbytes
Step Temp PotEng 
       0            0            0 
      10          1.5         -2.5 
Loop time of 0.001 on 1 procs for 10 steps with 8 atoms

Step Time v_ffri v_fnor v_mu 
       0            0          100         1000          0.1 
       5          0.1          200         1000          0.2 
WARNING: something happened (src/foo.cpp:1)
      10          0.2          300         1000          0.3 
Loop time of 0.001 on 1 procs for 10 steps with 8 atoms

Step Time v_ffri v_fnor v_mu 
      10          0.2          300         1000          0.3 
      15          0.3          400         1000          0.4 
      20          0.4          nan         1000          nan 
"""


def sawtooth(n_periods=10, rise=200, drop=100, dt=0.01, lo=1000.0, hi=2000.0):
    """F rising for `rise` samples and dropping for `drop` samples, exactly."""
    per = rise + drop
    i = np.arange(n_periods * per + 1)
    ph = i % per
    f = np.where(ph < rise, lo + (hi - lo) * ph / rise, hi - (hi - lo) * (ph - rise) / drop)
    return i * dt, f


def test_log_tables_and_continued_runs(tmp_path):
    p = tmp_path / "log.test"
    p.write_text(LOG)
    t = A.read_log(str(p))
    assert [x["columns"] for x in t] == [["Step", "Temp", "PotEng"]] + \
        [["Step", "Time", "v_ffri", "v_fnor", "v_mu"]] * 2
    assert t[1]["data"].shape == (3, 5)                       # WARNING line skipped
    s = A.load_series(str(p))                                 # last 2 runs, joined
    assert s["Step"].tolist() == [0, 5, 10, 15, 20]           # repeated step 10 dropped
    assert s["v_ffri"][:4].tolist() == [100, 200, 300, 400] and np.isnan(s["v_ffri"][4])
    assert A.load_series(str(p), run=0)["PotEng"].tolist() == [0, -2.5]
    assert A.last_thermo_row(str(p))["Step"] == 20
    r = A.friction_analysis(s, skip_fraction=0.0)
    assert r["columns"]["mu"] == "v_mu" and r["columns"]["time"] == "Time"
    assert r["sliding_distance"] == pytest.approx(50 * 0.4)  # V = 50 m/s = um/us
    assert r["mu"]["n"] == 4 and r["mu"]["mean"] == pytest.approx(0.25)   # nan skipped


def test_steady_window_statistics():
    # 1000 samples over 2 us at 50 m/s: 100 um; mu = 0.5 in the first 20 um
    # (transient), then alternating 0.12 / 0.16 -> mean 0.14, min 0.12, max 0.16
    t = np.linspace(0, 2.0, 1001)
    d = 50 * t
    mu = np.where(d < 20, 0.5, np.where(np.arange(len(t)) % 2, 0.16, 0.12))
    s = {"Time": t, "v_mu": mu, "v_fnor": np.full_like(t, 1e4), "v_ffri": mu * 1e4}
    r = A.friction_analysis(s)                              # default: skip first 20 %
    assert r["steady_from_distance"] == pytest.approx(20.0)
    assert (r["mu"]["min"], r["mu"]["max"]) == (0.12, 0.16)
    assert r["mu"]["mean"] == pytest.approx(0.14, abs=1e-4)
    assert r["n_steady"] == 801
    r = A.friction_analysis(s, skip_distance=50.0)
    assert r["steady_from_distance"] == 50.0 and r["n_steady"] == 501
    # mu from F_fri / F_nor when there is no mu column; other names and V
    s2 = {"t_us": t, "Ff": mu * 2e4, "Fn": np.full_like(t, 2e4)}
    r = A.friction_analysis(s2, time="t_us", ffri="Ff", fnor="Fn", V=25.0,
                            skip_distance=10.0)
    assert r["columns"]["mu"] == "ffri/fnor"
    assert r["sliding_distance"] == pytest.approx(50.0)
    assert (r["mu"]["min"], r["mu"]["max"]) == (0.12, 0.16)
    # step * dt instead of time
    s3 = {"Step": np.arange(len(t)) * 10.0, "mu": mu}
    r = A.friction_analysis(s3, dt=2e-4)
    assert r["sliding_distance"] == pytest.approx(100.0)
    with pytest.raises(A.AnalysisError, match="no column"):
        A.friction_analysis(s, mu="c_nope")


def test_stick_slip_sawtooth_ratio_two():
    t, f = sawtooth(rise=200, drop=100)
    r = A.stick_slip(t, f)
    assert r["ratio"] == pytest.approx(2.0, rel=1e-12)
    assert r["stick_time"] == pytest.approx(2.0) and r["slip_time"] == pytest.approx(1.0)
    assert r["period"] == pytest.approx(3.0) and r["amplitude"] == pytest.approx(1000.0)
    assert r["n_stick"] >= 8 and r["n_slip"] >= 8
    # other ratios, and a window that starts mid-leg (the cut-off leg is not counted)
    t, f = sawtooth(rise=300, drop=100)
    assert A.stick_slip(t[37:], f[37:])["ratio"] == pytest.approx(3.0, rel=1e-12)
    t, f = sawtooth(rise=100, drop=200)
    assert A.stick_slip(t, f)["ratio"] == pytest.approx(0.5, rel=1e-12)
    # noise below the reversal threshold does not make legs; the ratio stays near 2
    t, f = sawtooth(rise=200, drop=100)
    rng = np.random.default_rng(7)
    r = A.stick_slip(t, f + 10.0 * rng.standard_normal(len(f)))
    assert r["n_stick"] in (9, 10) and r["ratio"] == pytest.approx(2.0, rel=0.05)
    # a threshold above the amplitude finds no stick-slip
    assert np.isnan(A.stick_slip(t, f, reversal=5000.0)["ratio"])


def test_friction_analysis_stick_slip_in_steady_window():
    t, f = sawtooth(n_periods=12)
    f = f.copy()
    f[t < 3.0] = 5000.0 * t[t < 3.0] / 3.0          # a transient ramp in the first 3 us
    s = {"Time": t, "F_fri": f, "F_nor": np.full_like(t, 1e4)}
    r = A.friction_analysis(s, skip_distance=50 * 3.0)
    assert r["stick_slip"]["ratio"] == pytest.approx(2.0, rel=1e-12)
    assert r["mu"]["max"] == pytest.approx(0.2) and r["mu"]["min"] == pytest.approx(0.1)


def test_linear_fits():
    x = np.array([5, 10, 20, 40, 80.0])
    y = 0.1382 - 5.2e-5 * x
    r = A.linear_fit(x, y)
    assert r["slope"] == pytest.approx(-5.2e-5, rel=1e-9)
    assert r["intercept"] == pytest.approx(0.1382, rel=1e-12)
    assert r["r2"] == pytest.approx(1.0) and r["n"] == 5
    rng = np.random.default_rng(3)
    r = A.linear_fit(x, y + 1e-4 * rng.standard_normal(5))
    assert 0.5 < r["r2"] < 1.0
    with pytest.raises(A.AnalysisError):
        A.linear_fit([1.0, 1.0], [2.0, 3.0])


def write_sweep_csv(path, var, xs, ys, status=None):
    with open(path, "w") as f:
        f.write("point,%s,status,mu_mean,elapsed_s,log,error\n" % var)
        for k, (x, y) in enumerate(zip(xs, ys)):
            st = status[k] if status else "ok"
            f.write("%d,%s,%s,%s,1.0,log.%d,\n" % (k + 1, x, st, "" if st != "ok" else
                                                    repr(y), k))


def test_fit_cli_amplitude_extrapolation(tmp_path):
    # the paper's Fig. 5d: mu linear in N_am, 0.163 at N_am -> 0
    p = str(tmp_path / "amp.csv")
    write_sweep_csv(p, "N_am", [1, 3, 5, 7, 9, 11], [0.163 + 0.1387 * n for n in
                                                     [1, 3, 5, 7, 9, 11]],
                    status=["ok"] * 5 + ["failed"])
    out = subprocess.run([PY, os.path.join(TOOLS, "asph-analyze"), "fit", p, "--x", "N_am",
                          "--json", "--at", "3"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    assert r["n"] == 5                                         # the failed row left out
    assert r["intercept"] == pytest.approx(0.163, rel=1e-10)
    assert r["slope"] == pytest.approx(0.1387, rel=1e-10)
    assert r["at"]["3.0"] == pytest.approx(0.163 + 3 * 0.1387)
    out = subprocess.run([PY, os.path.join(TOOLS, "asph-analyze"), "fit", p, "--x", "N_am"],
                         capture_output=True, text=True)
    assert "extrapolated to N_am = 0: 0.163" in out.stdout


def test_fit_from_logs(tmp_path):
    # y from each sweep row's log: steady mean mu of a sawtooth offset by the load
    rows = []
    for k, load in enumerate([5000, 10000, 20000]):
        t, f = sawtooth(n_periods=4)
        mu = (f - 1000.0) / 1000.0 * 0.04 + 0.12 - 1e-6 * load   # mean 0.14 - 1e-6 load
        lines = ["Step Time v_mu"] + ["%d %.6f %.12g" % (i, tt, m)
                                      for i, (tt, m) in enumerate(zip(t, mu))]
        (tmp_path / ("log.%d" % k)).write_text("\n".join(lines) + "\nLoop time of 1\n")
        rows.append(load)
    p = str(tmp_path / "load.csv")
    write_sweep_csv(p, "load", rows, [0, 0, 0])
    x, y = A.sweep_points(p, "load", None, from_logs=True, skip_fraction=0.0)
    assert x.tolist() == rows
    # exact steady means of the sampled sawtooth
    t, f = sawtooth(n_periods=4)
    m0 = np.mean((f - 1000.0) / 1000.0 * 0.04 + 0.12)
    assert y == pytest.approx([m0 - 1e-6 * L for L in rows], rel=1e-9)
    assert A.linear_fit(x, y)["slope"] == pytest.approx(-1e-6, rel=1e-6)


def test_friction_cli_text_and_errors(tmp_path):
    p = tmp_path / "log.test"
    p.write_text(LOG)
    out = subprocess.run([PY, os.path.join(TOOLS, "asph-analyze"), "friction", str(p),
                          "--skip-fraction", "0"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "mu (v_mu): mean 0.25  min 0.1  max 0.4" in out.stdout
    out = subprocess.run([PY, os.path.join(TOOLS, "asph-analyze"), "friction", str(p),
                          "--mu", "c_x"], capture_output=True, text=True)
    assert out.returncode == 2 and "no column 'c_x'" in out.stderr
    out = subprocess.run([PY, os.path.join(TOOLS, "asph-analyze"), "--help"],
                         capture_output=True, text=True)
    assert out.returncode == 0 and "friction" in out.stdout and "fit" in out.stdout


@pytest.mark.skipif(not (LMP and os.path.exists(LMP)), reason="lmp_asph not available")
def test_lammps_log_of_a_known_sawtooth(tmp_path):
    """LAMMPS itself prints a sawtooth F_fri (20 steps up, 10 down) and a constant F_nor
    in its thermo output; the analysis of that log gives stick/slip = 2."""
    from asph_testutil import run_lmp
    script = """units micro
atom_style atomic
region b block 0 4 0 4 0 4
create_box 1 b
create_atoms 1 single 1 1 1
mass 1 1.0
pair_style zero 1.0
pair_coeff * *
timestep 0.001
variable ph equal step%30
variable ffri equal (v_ph<20)*(1000+50*v_ph)+(v_ph>=20)*(2000-100*(v_ph-20))
variable fnor equal 10000
variable mu equal v_ffri/v_fnor
thermo_style custom step time v_ffri v_fnor v_mu
thermo 1
run 600
"""
    p = run_lmp(script, cwd=str(tmp_path), args=["-log", "log.saw"])
    assert p.returncode == 0, p.out[-2000:]
    out = subprocess.run([PY, os.path.join(TOOLS, "asph-analyze"), "friction",
                          str(tmp_path / "log.saw"), "--json"], capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    ss = r["stick_slip"]
    assert ss["ratio"] == pytest.approx(2.0, rel=1e-9)
    assert ss["stick_time"] == pytest.approx(0.020, rel=1e-9)
    assert ss["slip_time"] == pytest.approx(0.010, rel=1e-9)
    assert r["sliding_distance"] == pytest.approx(50 * 0.6)
    assert r["mu"]["min"] == 0.1 and r["mu"]["max"] == 0.2


# ---- whole periods: mean and energy changes over whole oscillation periods ----------

A_LAT = 0.7374                # lattice spacing, um: the period of sliding over it
H = 0.0309                    # um of sliding between thermo rows (2 steps at 50 m/s)


def test_detect_period_lattice_and_corrugation():
    rng = np.random.default_rng(7)
    d = np.arange(0.0, 18.0, H)
    lat = np.sin(2 * np.pi * d / A_LAT)
    got = A.detect_period(d, lat + 0.05 * rng.standard_normal(len(d)) + 0.01 * d)
    assert got == pytest.approx(A_LAT, rel=2e-3)
    # lattice and a corrugation of 8 lattice spacings: the fundamental is 8 a
    both = lat + 0.5 * np.sin(2 * np.pi * d / (8 * A_LAT) + 0.3)
    assert A.detect_period(d, both) == pytest.approx(8 * A_LAT, rel=3e-3)
    # irregular sampling (a variable time step) is resampled
    dj = np.sort(d + rng.uniform(-0.3, 0.3, len(d)) * H)
    assert A.detect_period(dj, np.sin(2 * np.pi * dj / 2.5)) == pytest.approx(2.5, rel=3e-3)
    # no period: noise, a straight line, or a period longer than half the window
    with pytest.raises(A.AnalysisError):
        A.detect_period(d, rng.standard_normal(len(d)))
    with pytest.raises(A.AnalysisError):
        A.detect_period(d, 3.0 * d)
    with pytest.raises(A.AnalysisError):
        A.detect_period(d, np.sin(2 * np.pi * d / 12.0))


def _friction_series(T=8 * A_LAT, length=22.5, V=50.0):
    d = np.arange(0.0, length + 1e-9, H)
    mu = 0.1 + 0.05 * np.sin(2 * np.pi * d / T + 3.0) + 0.02 * np.sin(2 * np.pi * d / A_LAT)
    fnor = 3000.0 + 0.0 * d
    return {"Step": np.arange(len(d)) * 2.0, "Time": d / V, "c_fric[1]": mu * fnor,
            "c_fric[2]": fnor, "c_fric[3]": mu}


def test_friction_mean_over_whole_periods():
    T = 8 * A_LAT
    s = _friction_series(T)
    plain = A.friction_analysis(s)                      # last 80 %: 3.05 periods
    assert abs(plain["mu"]["mean"] - 0.1) > 1e-3        # the cut-off swing
    r = A.friction_analysis(s, period="auto")
    p = r["period"]
    assert p["period"] == pytest.approx(T, rel=3e-3) and p["n_periods"] == 3
    assert p["window"][1] == pytest.approx(s["Time"][-1] * 50.0)
    assert p["window"][1] - p["window"][0] == pytest.approx(3 * p["period"])
    assert r["mu"]["mean"] == pytest.approx(0.1, abs=1e-4)
    assert r["ffri"]["mean"] == pytest.approx(300.0, abs=0.3)
    assert r["mu"]["max"] == pytest.approx(0.17, abs=2e-3)
    g = A.friction_analysis(s, period=T)                # given: the same window
    assert g["period"]["source"] == "given" and g["mu"]["mean"] == pytest.approx(0.1, abs=1e-5)
    lat = A.friction_analysis(s, period="lattice")      # whole lattice periods only
    assert lat["period"]["period"] == A_LAT and lat["period"]["n_periods"] == 24
    with pytest.raises(A.AnalysisError, match="shorter than one period"):
        A.friction_analysis(s, period=30.0)
    with pytest.raises(A.AnalysisError):
        A.friction_analysis(s, period="sometimes")


def _energy_series(length=20.0, swing=25.0, w_in=0.46, V=50.0):
    """A closing balance whose contact energy swings with the lattice period while
    the anchors put in w_in over the run: the damping removes W_in (0.7 by the
    slider's, 0.3 by the substrate's) and the slider's damping takes up the swing."""
    d = np.arange(0.0, length + 1e-9, H)
    W = w_in * d / length
    ucon = 1000.0 + swing * np.sin(2 * np.pi * d / A_LAT)
    dsb = 0.3 * W
    dsl = 0.7 * W - (ucon - ucon[0])
    zero = 0.0 * d
    en = [W, dsl + dsb, zero, zero, zero, zero, ucon, zero, zero]
    ebal = en[3] + en[4] + en[5] + en[6] + en[7] + en[1] + en[2] - en[0]
    s = {"Time": d / V, "f_dsl": dsl, "f_dsb": dsb}
    for k, v in enumerate(en + [ebal]):
        s["c_en[%d]" % (k + 1)] = v
    return s


def test_energy_shares_over_whole_periods():
    s = _energy_series()
    plain = A.energy_analysis(s, parts=("f_dsl", "f_dsb"))
    assert abs(plain["share_of_W_in"]["E_damp"] - 1.0) > 5      # meaningless mid-period
    r = A.energy_analysis(s, parts=("f_dsl", "f_dsb"), period="auto")
    assert r["period"]["column"] == "c_en[7]"
    assert r["period"]["period"] == pytest.approx(A_LAT, rel=2e-3)
    sh = r["share_of_W_in"]
    assert sh["E_damp"] == pytest.approx(1.0, abs=0.01)
    assert sh["f_dsl"] == pytest.approx(0.7, abs=0.01)
    assert sh["f_dsb"] == pytest.approx(0.3, abs=1e-6)
    assert abs(sh["U_con"]) < 0.01
    # the change between the means over the first and the last period: n - 1 periods
    n, T = r["period"]["n_periods"], r["period"]["period"]
    assert r["window"][1] - r["window"][0] == pytest.approx(n * T)
    assert r["delta"]["W_in"] == pytest.approx(0.46 * (n - 1) * T / 20.0, rel=1e-6)
    assert abs(r["residual"]) < 1e-9
    with pytest.raises(A.AnalysisError, match="needs two"):
        A.energy_analysis(s, period=10.0)


def test_period_cli(tmp_path):
    s = _energy_series()
    f = _friction_series(length=20.0)
    n = len(s["Time"])
    cols = ["Step", "Time", "c_fric[1]", "c_fric[2]", "c_fric[3]"] + \
        ["c_en[%d]" % k for k in range(1, 11)] + ["f_dsl", "f_dsb"]
    data = [f["Step"][:n], s["Time"], f["c_fric[1]"][:n], f["c_fric[2]"][:n],
            f["c_fric[3]"][:n]] + [s[c] for c in cols[5:]]
    rows = "\n".join(" ".join("%.12g" % v for v in row) for row in np.column_stack(data))
    p = tmp_path / "log.per"
    p.write_text("LAMMPS (29 Sep 2021)\n" + " ".join(cols) + "\n" + rows + "\nLoop time of 1\n")
    out = subprocess.run([PY, os.path.join(TOOLS, "asph-analyze"), "energy", str(p),
                          "--part", "f_dsl", "--part", "f_dsb", "--period", "auto"],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "whole periods: 21 x 0.737" in out.stdout and "found from c_en[7]" in out.stdout
    out = subprocess.run([PY, os.path.join(TOOLS, "asph-analyze"), "friction", str(p),
                          "--period", str(8 * A_LAT), "--json"],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    assert r["period"]["n_periods"] == 2 and r["mu"]["mean"] == pytest.approx(0.1, abs=1e-4)


def test_g_columns_by_name():
    """the G_ij columns asph-plot gtensor takes by default: names ending in G11, G_12,
    g33, G[2][3], the orientations example's v_mG11; not other columns or words"""
    taken = {"v_mG11": (1, 1), "v_G11": (1, 1), "G_12": (1, 2), "g33": (3, 3),
             "G23": (2, 3), "v_g_1_2": (1, 2), "cG[2][3]": (2, 3)}
    for name, ij in taken.items():
        m = A.G_COLUMN_RE.search(name)
        assert m and (int(m.group(1)), int(m.group(2))) == ij, name
    for name in ("c_g[1]", "c_gm[1]", "c_gm[12]", "c_fric[3]", "Step", "flag12", "gm11"):
        assert not A.G_COLUMN_RE.search(name), name


def _run_part(steps, t0_step, dt=0.01):
    """Rows of a run that (re)started at step t0_step: Time from 0 there, mu a sine of
    the step, so that a correct join is the uninterrupted series."""
    s = np.asarray(steps, dtype=float)
    return {"Step": s, "Time": (s - t0_step) * dt, "v_mu": 0.5 + 0.1 * np.sin(s / 7.0),
            "v_d": s * 0.5}


def test_join_runs_continuations():
    whole = _run_part(range(0, 101), 0)
    # part 1 logged to step 60; restarted from step 50 (rows 50-60 replaced), its log
    # cut at 80; restarted from step 85 (no row of 85 before it: time extrapolated)
    parts = [_run_part(range(0, 61), 0), _run_part(range(50, 81), 50),
             _run_part(range(85, 101), 85)]
    j = A.join_runs(parts)
    keep = (whole["Step"] <= 80) | (whole["Step"] >= 85)
    for c in whole:
        np.testing.assert_allclose(j[c], whole[c][keep], rtol=0, atol=1e-12)
    r1 = A.friction_analysis(j, mu="v_mu", distance="v_d", skip_fraction=0)
    assert r1["n_samples"] == keep.sum()
    # the command line joins the same way, and names every file
    with pytest.raises(A.AnalysisError, match="starts at step"):
        A.join_runs([parts[1], parts[0]])
    # the columns all parts have
    two = A.join_runs([parts[0], {"Step": parts[1]["Step"], "Time": parts[1]["Time"]}])
    assert sorted(two) == ["Step", "Time"] and len(two["Step"]) == 81
    with pytest.raises(A.AnalysisError, match="needs a Step column"):
        A.join_runs([parts[0], {"Time": parts[1]["Time"]}])


def test_friction_cli_joins_logs(tmp_path):
    def log(part):
        rows = "\n".join("%d %.6g %.6g %.6g" % (s, t, m, d) for s, t, m, d in
                         zip(part["Step"], part["Time"], part["v_mu"], part["v_d"]))
        return "Step Time v_mu v_d\n%s\nLoop time of 1 on 1 procs for 1 steps with 1 atoms\n" % rows
    p1, p2 = tmp_path / "log.1", tmp_path / "log.2"
    p1.write_text(log(_run_part(range(0, 61), 0)))
    p2.write_text(log(_run_part(range(50, 101), 50)))
    out = subprocess.run([PY, os.path.join(TOOLS, "asph-analyze"), "friction", str(p1),
                          str(p2), "--mu", "v_mu", "--distance", "v_d", "--skip-fraction",
                          "0", "--json"], capture_output=True, text=True, check=True).stdout
    r = json.loads(out)
    whole = _run_part(range(0, 101), 0)
    assert r["n_samples"] == 101
    assert abs(r["mu"]["mean"] - whole["v_mu"].mean()) < 1e-6
