"""Commands whose meaning depends on the time step, with fix asph's CFL step (cfl).

fix asph sets the run's time step before any fix reads it in its init(), so fix
deform (every box style, x and xy, remap x and remap v) and fix move (linear, wiggle,
rotate) follow their analytic paths with the CFL step from the first step of the
first run, whichever order the fixes were defined in, and in later runs. A step held
constant by dtmax is the case of every path below (dt = dtmax from the first step).

A step that changes in the run is refused, with an error naming the fix, where LAMMPS
cannot follow it: fix move, fix deform with a rate (vel, erate, trate, wiggle), fix
deform remap v. fix deform final/delta/scale/volume with remap x follow the changing
step (their path is laid out over the steps of the run), and fix deform variable with
the variables of `time`. fix dt/reset beside fix asph cfl (two fixes setting the step)
is refused at the run start.

Catches: the box path taken with LAMMPS' default time step (units micro: 2 us) while
the run steps with the CFL step (Lx 8.85 -> 894 um in 100 steps), remap v with a box
velocity 200 times too small, fix move refusing the CFL step or moving with the wrong
step, a command that cannot follow a changing step running on silently."""

import math

import numpy as np
import pytest

from asph_testutil import expect_error, new_lammps, run_lmp

D = 0.01          # dtmax: below the CFL step of the block (about 0.033), LAMMPS' default is 2
N1, N2 = 20, 10   # the first run, a later run


def block(prism=False, xy0=0.0, thermal=False):
    region = (f"region box prism 0 8 0 8 0 8 {xy0} 0 0" if prism
              else "region box block 0 8 0 8 0 8")
    return f"""units micro
atom_style asph
atom_modify map array
boundary p p p
comm_modify vel yes
lattice sc 1.0
{region}
create_box 1 box
create_atoms 1 box
mass 1 1.061
asph_shape all 0.8 0.8 0.8 0 0 0 rho 1.061 u 1.0
pair_style asph shear 100
pair_coeff 1 1 4.5
{"velocity all create 300 4928 loop geom" if thermal else ""}
"""


def run_path(script, runs, path_file):
    """run the script and the runs; the box path (step, dt, lx, ly, lz, xy, xz, yz) of
    every step from fix print"""
    lmp = new_lammps()
    try:
        lmp.commands_string(script)
        lmp.command(f'fix pr all print 1 "$(step) $(dt:%.17g) $(lx:%.17g) $(ly:%.17g) '
                    f'$(lz:%.17g) $(xy:%.17g) $(xz:%.17g) $(yz:%.17g)" file {path_file} '
                    'screen no')
        starts = []
        for n in runs:
            lo, hi, xy, yz, xz, _, _ = lmp.extract_box()
            starts.append((lmp.extract_global("ntimestep"), np.subtract(hi, lo), xy, xz, yz))
            lmp.command(f"run {n}")
    finally:
        lmp.close()
    # fix print prints at the start of each run too: one row per step
    rows = {int(r[0]): r for r in np.loadtxt(path_file, comments="#")}
    return starts, np.array([rows[k] for k in sorted(rows) if k > 0])


# analytic paths: (start value, steps into the run n, steps of the run N, step dt) -> value
PATHS = {
    "final 0 8.4": lambda L, n, N, dt: L + (8.4 - L) * n / N,
    "delta -0.1 0.3": lambda L, n, N, dt: L + 0.4 * n / N,
    "scale 1.05": lambda L, n, N, dt: L * (1 + 0.05 * n / N),
    "vel 2.0": lambda L, n, N, dt: L + 2.0 * n * dt,
    "erate 0.5": lambda L, n, N, dt: L * (1 + 0.5 * n * dt),
    "trate 0.5": lambda L, n, N, dt: L * math.exp(0.5 * n * dt),
    "wiggle 0.2 0.1": lambda L, n, N, dt: L + 0.2 * math.sin(2 * math.pi * n * dt / 0.1),
    "variable v_dl v_rl": lambda L, n, N, dt: L + 0.3 * n * dt,
}
# the same for the tilt xy (Ly = 8 stays)
TILT = {
    "final 0.4": lambda T, n, N, dt: T + (0.4 - T) * n / N,
    "delta 0.4": lambda T, n, N, dt: T + 0.4 * n / N,
    "vel 2.0": lambda T, n, N, dt: T + 2.0 * n * dt,
    "erate 0.5": lambda T, n, N, dt: T + 0.5 * 8.0 * n * dt,
    "trate 0.5": lambda T, n, N, dt: T * math.exp(0.5 * n * dt),
    "wiggle 0.2 0.1": lambda T, n, N, dt: T + 0.2 * math.sin(2 * math.pi * n * dt / 0.1),
    "variable v_dl v_rl": lambda T, n, N, dt: T + 0.3 * n * dt,
}
VARS = "variable dl equal 0.3*elapsed*dt\nvariable rl equal 0.3\n"


def check_path(starts, rows, runs, value, col, where):
    dt = rows[:, 1]
    assert np.all(dt == D), f"{where}: dt {sorted(set(dt))} is not the CFL step's dtmax {D}"
    k = 0
    for (step0, *_), start, n_run in zip(starts, value, runs):
        for n in range(1, n_run + 1):
            assert rows[k, 0] == step0 + n
            want = start(n, n_run)
            assert abs(rows[k, col] - want) <= 1e-9 * max(1.0, abs(want)), \
                f"{where}: step {step0 + n}: {rows[k, col]!r}, analytic {want!r}"
            k += 1


@pytest.mark.parametrize("remap", ["x", "none"])
@pytest.mark.parametrize("style", list(PATHS))
def test_deform_x_first_and_later_runs(tmp_path, style, remap):
    """fix deform x <style>, defined before fix asph cfl, on the first run and a later one"""
    script = block() + VARS + f"fix d all deform 1 x {style} remap {remap}\n" \
        f"fix int all asph cfl 0.3 dtmax {D}\n"
    starts, rows = run_path(script, (N1, N2), tmp_path / "path.txt")
    f = PATHS[style]
    value = [lambda n, N, L=s[1][0]: f(L, n, N, D) for s in starts]
    check_path(starts, rows, (N1, N2), value, 2, f"x {style} remap {remap}")


@pytest.mark.parametrize("style", list(TILT))
def test_deform_xy_first_and_later_runs(tmp_path, style):
    """fix deform xy <style> (remap x), defined before fix asph cfl"""
    xy0 = 0.5 if style.startswith("trate") else 0.0
    script = block(prism=True, xy0=xy0) + VARS + f"fix d all deform 1 xy {style} remap x\n" \
        f"fix int all asph cfl 0.3 dtmax {D}\n"
    starts, rows = run_path(script, (N1, N2), tmp_path / "path.txt")
    f = TILT[style]
    value = [lambda n, N, T=s[2]: f(T, n, N, D) for s in starts]
    check_path(starts, rows, (N1, N2), value, 5, f"xy {style}")


def test_deform_volume(tmp_path):
    """x erate with y volume: Ly = V0 / (Lx Lz), Lz fixed"""
    script = block() + "fix d all deform 1 x erate 0.5 y volume remap x\n" \
        f"fix int all asph cfl 0.3 dtmax {D}\n"
    starts, rows = run_path(script, (N1, N2), tmp_path / "path.txt")
    value = [lambda n, N, L=s[1][0]: L * (1 + 0.5 * n * D) for s in starts]
    check_path(starts, rows, (N1, N2), value, 2, "x erate")
    assert np.allclose(rows[:, 3] * rows[:, 2] * rows[:, 4], 512.0, rtol=1e-12, atol=0)


@pytest.mark.parametrize("dim,style,ramp,rate", [
    ("x", "erate 0.5", "vx -2.0 2.0 x 0 8", None),
    ("x", "final 0 8.4", "vx 0 {v} x 0 8", 0.4 / D),    # over the 1 step of the run
    ("xy", "erate 0.5", "vx 0 4.0 y 0 8", 0.5 * 8),
    ("xy", "vel 2.0", "vx 0 2.0 y 0 8", 2.0),
])
def test_remap_v_box_velocity(tmp_path, dim, style, ramp, rate):
    """remap v: the box velocity (h_rate) that LAMMPS adds across the periodic boundary
    and that compute temp/deform takes as the streaming velocity is the box's change per
    CFL step: a velocity ramp equal to it has (almost) no temperature/deform at step 1"""
    lmp = new_lammps()
    try:
        lmp.commands_string(block(prism=dim == "xy"))
        lmp.command("velocity all ramp " + ramp.format(v=rate) + " sum no units box")
        lmp.commands_string(f"""fix d all deform 1 {dim} {style} remap v
fix int all asph cfl 0.3 dtmax {D}
compute tdef all temp/deform
compute tall all temp
thermo_style custom step dt c_tdef c_tall
run 1""")
        assert lmp.extract_global("dt") == D
        tdef = lmp.extract_compute("tdef", 0, 0)
        tall = lmp.extract_compute("tall", 0, 0)
    finally:
        lmp.close()
    assert tall > 0 and tdef < 1e-6 * tall, (tdef, tall)


MOVE = {
    "linear 0.5 0 0": lambda x0, t: x0 + np.array([0.5 * t, 0, 0]),
    "wiggle 0.1 0 0 0.1": lambda x0, t: x0 + np.array([0.1 * math.sin(2 * math.pi * t / 0.1),
                                                       0, 0]),
    "rotate 4 4 4 0 0 1 1.0": lambda x0, t: np.array(
        [4 + (x0[0] - 4) * math.cos(2 * math.pi * t) - (x0[1] - 4) * math.sin(2 * math.pi * t),
         4 + (x0[0] - 4) * math.sin(2 * math.pi * t) + (x0[1] - 4) * math.cos(2 * math.pi * t),
         x0[2]]),
}


@pytest.mark.parametrize("style", list(MOVE))
def test_move_first_and_later_runs(style):
    """fix move, defined before fix asph cfl, moves its atoms on the analytic path with
    the CFL step (dtmax) over two runs; fix asph integrates the others"""
    lmp = new_lammps()
    try:
        lmp.commands_string(block() + f"""region mid block 2.5 4.5 2.5 4.5 2.5 4.5 units box
group mv region mid
group rest subtract all mv
fix mv mv move {style}
fix int rest asph cfl 0.3 dtmax {D}""")
        x = lmp.numpy.extract_atom("x")
        tag = lmp.numpy.extract_atom("id")
        ids = [int(t) for t, p in zip(tag, x) if 2.5 < p[0] < 4.5 and 2.5 < p[1] < 4.5
               and 2.5 < p[2] < 4.5]
        assert len(ids) == 8
        x0 = {int(t): p.copy() for t, p in zip(tag, x) if int(t) in ids}
        steps = 0
        for n in (N1, N2):
            lmp.command(f"run {n}")
            steps += n
            assert lmp.extract_global("dt") == D
            x = lmp.numpy.extract_atom("x")
            tag = lmp.numpy.extract_atom("id")
            for t, p in zip(tag, x):
                if int(t) in x0:
                    want = MOVE[style](x0[int(t)], steps * D)
                    assert np.allclose(p, want, rtol=0, atol=1e-10), (style, int(t), p, want)
    finally:
        lmp.close()


# a step that changes in the run (thermal velocities change rho and u, so the CFL
# estimate, every step) and a command that cannot follow it: an error naming both
@pytest.mark.parametrize("fix,pattern", [
    ("fix d all deform 1 x erate 0.5 remap x", r"fix d \(deform x erate\) cannot follow"),
    ("fix d all deform 1 x vel 1.0 remap x", r"fix d \(deform x vel\) cannot follow"),
    ("fix d all deform 1 x trate 0.5 remap x", r"fix d \(deform x trate\) cannot follow"),
    ("fix d all deform 1 xy wiggle 0.2 0.1 remap x",
     r"fix d \(deform xy wiggle\) cannot follow"),
    ("fix d all deform 1 x final 0 8.4 remap v", r"fix d \(deform remap v\) cannot follow"),
    ("fix mv mv move linear 0.5 0 0", r"fix mv \(move\) cannot follow"),
])
def test_changing_step_refused(fix, pattern):
    script = block(prism="xy" in fix, thermal=True) + \
        "region mid block 2.5 4.5 2.5 4.5 2.5 4.5 units box\ngroup mv region mid\n" \
        "group rest subtract all mv\n" + fix + "\nfix int rest asph cfl 0.3\nrun 20\n"
    line = expect_error(script, r"fix asph int: the CFL time step changes from \S+ to \S+ at "
                        r"step \d+, and " + pattern + r".*dtmax")
    assert "ERROR" in line


@pytest.mark.parametrize("style", ["final 0 8.4", "delta -0.1 0.3", "scale 1.05",
                                   "final 0 8.4 y volume"])
def test_changing_step_followed(tmp_path, style):
    """fix deform final/delta/scale (and volume beside them) with remap x follow a step
    that changes in the run: the box path is linear in the steps of the run"""
    script = block(thermal=True) + f"fix d all deform 1 x {style} remap x\n" \
        "fix int all asph cfl 0.3\n"
    starts, rows = run_path(script, (N1,), tmp_path / "path.txt")
    dt = rows[:, 1]
    assert len(set(dt)) > 5, "the CFL step did not change: the case tests nothing"
    L0 = starts[0][1][0]
    for k in range(N1):
        want = PATHS[style.replace(" y volume", "")](L0, k + 1, N1, None)
        assert abs(rows[k, 2] - want) < 1e-9 * want, (style, k + 1, rows[k, 2], want)
    if "volume" in style:
        assert np.allclose(rows[:, 2] * rows[:, 3] * rows[:, 4], 512.0, rtol=1e-12, atol=0)


def test_changing_step_variable(tmp_path):
    """fix deform x variable with a variable of the elapsed time (thermo keyword time,
    the sum of the steps taken) follows a step that changes in the run: Lx = L0 + 0.3 t
    at every step"""
    path = tmp_path / "path.txt"
    lmp = new_lammps()
    try:
        lmp.commands_string(block(thermal=True) + """variable dl equal 0.3*time
variable rl equal 0.3
fix d all deform 1 x variable v_dl v_rl remap x
fix int all asph cfl 0.3""")
        # after fix int: dt is the step the next step takes
        lmp.command(f'fix pr all print 1 "$(step) $(time:%.17g) $(lx:%.17g) $(dt:%.17g)" '
                    f'file {path} screen no')
        L0 = lmp.extract_box()[1][0] - lmp.extract_box()[0][0]
        lmp.command(f"run {N1}")
    finally:
        lmp.close()
    rows = np.loadtxt(path, comments="#")[1:]    # the first row: the run's start
    assert len(rows) == N1 and rows[-1, 0] == N1
    assert len(set(rows[:, 3])) > 5, "the CFL step did not change: the case tests nothing"
    # time is the sum of the steps taken
    assert np.allclose(rows[1:, 1], rows[0, 1] + np.cumsum(rows[:-1, 3]), rtol=1e-13, atol=0)
    err = np.abs(rows[:, 2] - (L0 + 0.3 * rows[:, 1])).max()
    # with elapsed*dt in the variable (the steps times the current step) instead: 1.3e-5
    assert err < 1e-12, err


def test_dt_reset_refused():
    """fix dt/reset and fix asph cfl both set the step every step: refused at the run start"""
    line = expect_error(block() + "fix dtr all dt/reset 1 NULL 0.02 0.05 units box\n"
                        "fix int all asph cfl 0.3\nrun 1\n",
                        r"fix asph int: cfl sets the time step every step, and fix dtr "
                        r"\(dt/reset\) sets it too; use one of them")
    assert "ERROR" in line
