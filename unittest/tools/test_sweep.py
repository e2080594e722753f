"""asph-sweep: values and results recorded per point, a failing point recorded and
the sweep going on, kill and resume (every point exactly once, finished points not run
again), a row cut short by a kill, MPI (in-process under mpirun, and a launcher).

The kill tests wait on events, never on the clock: each point of the script passes two
gates (`shell GATE x a` before its last output line, `shell GATE x b` after it), where
the gate script notes that it was reached and then waits until the test creates the
file that opens it. The test kills the sweep while a point waits at a known gate, and
waits for the point's process to be gone instead of sleeping."""

import csv
import os
import signal
import subprocess
import sys
import time

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
if TOOLS not in sys.path:
    sys.path.insert(0, TOOLS)

from asphtribo_tools import sweep as S  # noqa: E402

from asph_testutil import PYTHON as PY  # noqa: E402
# C++ exceptions always on in LAMMPS 8 Feb 2023+ (asph_testutil.EXCEPTIONS)
EXCEPTIONS = int(os.environ.get("ASPHTRIBO_LAMMPS_VERSION", "20210929")) >= 20230208
MPIEXEC = os.environ.get("ASPHTRIBO_MPIEXEC") or "mpirun"

# Plain LAMMPS (pair_style zero): the sweep's own logic, independent of the package.
SCRIPT = """units micro
atom_style atomic
region b block 0 ${w} 0 4 0 4
create_box 1 b
create_atoms 1 random 20 4711 NULL
mass 1 1.0
pair_style zero 1.0
pair_coeff * *
variable y equal v_x/3
variable natoms equal count(all)
thermo_style custom step time v_y
thermo 5
run ${nsteps}
print "RESULT r $(v_x*v_x:%.6f)"
shell ${gate} ${x} a
print "${x}" append ${runs}
shell ${gate} ${x} b
"""

# A gate: notes "VALUE GATE" in reached.txt, then waits until the file open.VALUE.GATE
# exists (both in the gate script's folder).
GATE = """#!/bin/sh
cd "$(dirname "$0")"
echo "$1 $2" >> reached.txt
while [ ! -e "open.$1.$2" ]; do sleep 0.01; done
"""


def clean_env():
    keep = ("OMPI_ALLOW_RUN_AS_ROOT", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM",
            "OMPI_MCA_rmaps_base_oversubscribe")
    env = {k: v for k, v in os.environ.items()
           if k in keep or not k.startswith(("OMPI_", "PMIX_", "OPAL_", "PRTE_"))}
    env["OMPI_ALLOW_RUN_AS_ROOT"] = env["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] = "1"
    return env


def mpi(np_):
    return [MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-np", str(np_)]


def make_input(tmp, gated=False, nsteps=10):
    """The input, its variables for -s and the file each point appends its value to;
    gated: points wait at the gates (class Gates), else they pass (gate = true)."""
    inp = os.path.join(tmp, "in.sweep")
    with open(inp, "w") as f:
        f.write(SCRIPT)
    runs = os.path.join(tmp, "runs.txt")
    gate = "true"
    if gated:
        gate = os.path.join(tmp, "gates", "gate.sh")
        os.makedirs(os.path.dirname(gate))
        with open(gate, "w") as f:
            f.write(GATE)
        os.chmod(gate, 0o755)
    return inp, {"w": "4", "nsteps": str(nsteps), "gate": gate, "runs": runs}, runs


def wait_for(cond, what, timeout=120):
    """Poll until cond() is true (the timeout only ends a hung test)."""
    t0 = time.monotonic()
    while not cond():
        if time.monotonic() - t0 > timeout:
            raise AssertionError("waited %d s for %s" % (timeout, what))
        time.sleep(0.01)


class Gates:
    """The gates of a sweep's points (GATE): which were reached, opening them, and the
    processes involved."""

    def __init__(self, tmp, gate):
        self.tmp, self.gate = tmp, gate
        self.dir = os.path.dirname(gate)
        self.seen = 0

    def reached(self):
        p = os.path.join(self.dir, "reached.txt")
        return open(p).read().split("\n")[:-1] if os.path.exists(p) else []

    def wait(self, value, gate):
        """Wait until the next gate reached is (value, gate)."""
        wait_for(lambda: len(self.reached()) > self.seen, "point %s at gate %s" % (value, gate))
        got = self.reached()[self.seen]
        self.seen += 1
        assert got == "%s %s" % (value, gate), (got, self.reached())

    def open(self, value, gate):
        open(os.path.join(self.dir, "open.%s.%s" % (value, gate)), "w").close()

    def _procs(self, match):
        out = []
        for pid in os.listdir("/proc"):
            try:
                with open("/proc/%s/cmdline" % pid, "rb") as f:
                    cmd = f.read().split(b"\0")
                if match(pid, [c.decode(errors="replace") for c in cmd]):
                    out.append(int(pid))
            except (OSError, ValueError):
                pass
        return out

    def workers(self):
        """The live point processes of this test's sweeps (cwd = tmp)."""
        def match(pid, cmd):
            return "asphtribo_tools.sweep" in cmd and "--worker" in cmd and \
                os.readlink("/proc/%s/cwd" % pid) == self.tmp
        return self._procs(match)

    def waiting(self):
        """Gate scripts still waiting (their point's process may be gone)."""
        return self._procs(lambda pid, cmd: self.gate in cmd)


def sargs(d, drop=()):
    """-s NAME VALUE for every variable of d but those in drop."""
    return [a for k, v in d.items() if k not in drop for a in ("-s", k, v)]


def sweep_cmd(*args):
    return [PY, os.path.join(TOOLS, "asph-sweep"), *args]


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def runs_of(path):
    return open(path).read().split() if os.path.exists(path) else []


def run(tmp, *args):
    return subprocess.run(sweep_cmd(*args), cwd=tmp, capture_output=True, text=True,
                          env=clean_env(), timeout=120)


def test_values_results_and_a_failing_point(tmp_path):
    tmp = str(tmp_path)
    inp, common, runs = make_input(tmp)
    out = os.path.join(tmp, "s.csv")
    p = run(tmp, inp, "-v", "x", "1", "2", "7", "-o", out, "-r",
            "y,r,v_y,Step,natoms,nope", *sargs(common))
    assert p.returncode == 0, p.stdout + p.stderr
    r = rows(out)
    assert [x["x"] for x in r] == ["1", "2", "7"]
    assert [x["point"] for x in r] == ["1", "2", "3"]
    assert all(x["status"] == "ok" for x in r)
    # variable (15 digits), RESULT line, last thermo row (thermo's 6 digits)
    assert [float(x["y"]) for x in r] == pytest.approx([1 / 3, 2 / 3, 7 / 3], rel=1e-14)
    assert [x["r"] for x in r] == ["1.000000", "4.000000", "49.000000"]
    assert [float(x["v_y"]) for x in r] == pytest.approx([1 / 3, 2 / 3, 7 / 3], rel=1e-5)
    assert [float(x["Step"]) for x in r] == [10, 10, 10]
    assert [float(x["natoms"]) for x in r] == [20, 20, 20]
    assert all(x["nope"] == "" and "no value for: nope" in x["error"] for x in r)
    assert all(os.path.exists(os.path.join(tmp, x["log"])) for x in r)
    assert "[3/3] x=7 ok" in p.stdout and "ETA" in p.stdout
    # a sweep over w in which w = abc makes `region` fail: that point is recorded as
    # failed, the others run
    out2 = os.path.join(tmp, "f.csv")
    args = (inp, "-v", "w", "4", "abc", "5", "-o", out2, "-r", "y", "-s", "x", "3",
            *sargs(common, ["w"]))
    p = run(tmp, *args)
    assert p.returncode == 1, p.stdout + p.stderr      # 1: some point failed
    r = rows(out2)
    assert [x["status"] for x in r] == ["ok", "failed", "ok"]
    assert "ERROR" in r[1]["error"] and "abc" in r[1]["error"]
    assert float(r[2]["y"]) == pytest.approx(1.0, rel=1e-14)
    # rerun: nothing to do (the failure is recorded); --retry-failed runs it again
    p = run(tmp, *args)
    assert "3 already" in p.stdout and "0 to run" in p.stdout
    p = run(tmp, *args, "--retry-failed")
    r = rows(out2)
    assert [x["w"] for x in r] == ["4", "5", "abc"] and r[2]["status"] == "failed"
    # a new CSV beside the old logs: the old ERROR log does not count, the point runs
    os.remove(out2)
    p = run(tmp, *args)
    r = rows(out2)
    assert [x["status"] for x in r] == ["ok", "failed", "ok"]
    assert "recorded on restart" not in r[1]["error"]
    assert not [f for f in os.listdir(os.path.join(tmp, "f.logs")) if f.endswith(".running")]


class GatedSweep:
    """Runs of one sweep command whose points wait at their gates; ends every process
    it started (and opens every gate, so that no gate script is left waiting)."""

    def __init__(self, tmp, values, common, args):
        self.g = Gates(os.path.realpath(tmp), common["gate"])
        self.values, self.args, self.tmp = values, args, tmp
        self.p = None

    def start(self):
        self.p = subprocess.Popen(self.args, cwd=self.tmp, stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL, env=clean_env(),
                                  start_new_session=True)

    def kill(self):
        """SIGKILL to the sweep's pid only; then wait until its point's process, whose
        gate is still closed, is gone too: a point outliving the sweep ends the test
        by the timeout."""
        assert len(self.g.workers()) == 1
        os.kill(self.p.pid, signal.SIGKILL)
        self.p.wait()
        wait_for(lambda: not self.g.workers(), "the point's process to end with the sweep")

    def close(self):
        if self.p and self.p.poll() is None:
            self.p.kill()
            self.p.wait()
        for v in self.values:
            for gate in "ab":
                self.g.open(v, gate)
        wait_for(lambda: not self.g.waiting(), "the gate scripts to end", timeout=30)


@pytest.fixture()
def gated(tmp_path):
    made = []

    def make(values, csvname):
        tmp = str(tmp_path)
        inp, common, runs = make_input(tmp, gated=True)
        out = os.path.join(tmp, csvname)
        args = sweep_cmd(inp, "-v", "x", *values, "-o", out, "-r", "y", "-q", *sargs(common))
        made.append(GatedSweep(tmp, values, common, args))
        return made[-1], out, runs

    yield make
    for s in made:
        s.close()


def test_kill_and_resume_runs_each_point_once(gated):
    s, out, runs = gated(["1", "2", "3", "4"], "k.csv")
    g = s.g
    s.start()
    g.wait("1", "a"), g.open("1", "a")
    g.wait("1", "b"), g.open("1", "b")
    g.wait("2", "a")                     # point 1 recorded, point 2 in its child process
    assert [x["x"] for x in rows(out)] == ["1"] and rows(out)[0]["status"] == "ok"
    s.kill()
    g.open("2", "a")      # point 2's orphaned gate script may go on: nothing is left to run
    wait_for(lambda: not g.waiting(), "point 2's gate script to end")
    assert [x["x"] for x in rows(out)] == ["1"]
    assert runs_of(runs) == ["1"]            # point 2 was killed before its end
    for v in s.values:
        g.open(v, "a"), g.open(v, "b")
    q = subprocess.run([a for a in s.args if a != "-q"], cwd=s.tmp, capture_output=True,
                       text=True, env=clean_env(), timeout=120)
    assert q.returncode == 0, q.stdout + q.stderr
    assert "1 already in k.csv, 3 to run" in q.stdout
    r = rows(out)
    assert [x["x"] for x in r] == ["1", "2", "3", "4"]          # each exactly once
    assert [float(x["y"]) for x in r] == pytest.approx([1 / 3, 2 / 3, 1, 4 / 3], rel=1e-14)
    assert runs_of(runs) == ["1", "2", "3", "4"]                # point 1 not run again
    # a third time: nothing left to run
    q = subprocess.run([a for a in s.args if a != "-q"], cwd=s.tmp, capture_output=True,
                       text=True, env=clean_env(), timeout=120)
    assert "4 already in k.csv, 0 to run" in q.stdout and len(rows(out)) == 4


def test_killed_at_known_points_every_point_exactly_once(gated):
    """Killed mid-point (the first, and one after two rows), and between a point's end
    and its row (twice), then run to the end: every point has one row; a point runs
    again only when it was killed before its row was written."""
    values = [str(v) for v in range(1, 7)]
    s, out, runs = gated(values, "r.csv")
    g = s.g

    def through(v, gate):
        g.wait(v, gate)
        g.open(v, gate)

    def recorded():
        return [x["x"] for x in rows(out)] if os.path.exists(out) else []

    s.start()                                      # 1: killed in point 1
    g.wait("1", "a")
    s.kill()
    assert recorded() == [] and runs_of(runs) == []
    s.start()                                      # 2: point 1 done, not recorded
    through("1", "a")
    g.wait("1", "b")
    s.kill()
    assert recorded() == [] and runs_of(runs) == ["1"]
    s.start()                                      # 3: points 1, 2 recorded, killed in 3
    through("1", "a"), through("1", "b"), through("2", "a"), through("2", "b")
    g.wait("3", "a")
    s.kill()
    assert recorded() == ["1", "2"] and runs_of(runs) == ["1", "1", "2"]
    s.start()                                      # 4: point 4 done, not recorded
    through("3", "a"), through("3", "b"), through("4", "a")
    g.wait("4", "b")
    s.kill()
    assert recorded() == ["1", "2", "3"] and runs_of(runs) == ["1", "1", "2", "3", "4"]
    for v in values:
        g.open(v, "a"), g.open(v, "b")
    q = subprocess.run([a for a in s.args if a != "-q"], cwd=s.tmp, capture_output=True,
                       text=True, env=clean_env(), timeout=120)
    assert q.returncode == 0, q.stdout + q.stderr
    assert "3 already in r.csv, 3 to run" in q.stdout
    r = rows(out)
    assert [x["x"] for x in r] == values and all(x["status"] == "ok" for x in r)
    assert [float(x["y"]) for x in r] == pytest.approx([int(v) / 3 for v in values],
                                                       rel=1e-14)
    assert runs_of(runs) == ["1", "1", "2", "3", "4", "4", "5", "6"]


def test_row_cut_short_is_removed_and_header_must_match(tmp_path):
    tmp = str(tmp_path)
    inp, common, runs = make_input(tmp)
    out = os.path.join(tmp, "c.csv")
    cols = S.header("x", ["y"])
    with open(out, "w") as f:
        f.write(",".join(cols) + "\n1,1,ok,0.3333333333333333,0.1,log.x,\n2,2,o")
    got = S.run_sweep(inp, "x", [1, 2, 3], out, results=["y"],
                      set_vars=common, cwd=tmp,
                      progress=False)
    assert [r["x"] for r in got] == ["1", "2", "3"]
    r = rows(out)
    assert [x["x"] for x in r] == ["1", "2", "3"]
    assert runs_of(runs) == ["2", "3"]
    with pytest.raises(S.SweepError, match="columns"):
        S.run_sweep(inp, "x", [1, 2, 3], out, results=["y", "r"], progress=False)
    with pytest.raises(S.SweepError, match="repeated"):
        S.run_sweep(inp, "x", [1, 1], os.path.join(tmp, "d.csv"), progress=False)


def _mpi_ok():
    try:
        return subprocess.run(mpi(1) + ["true"], capture_output=True,
                              env=clean_env(), timeout=60).returncode == 0
    except (OSError, subprocess.TimeoutExpired):
        return False


needs_mpi = pytest.mark.skipif(not _mpi_ok(), reason="no working mpirun")


@needs_mpi
def test_under_mpirun_all_ranks_run_rank0_writes_and_a_failure_is_resumed(tmp_path):
    tmp = str(tmp_path)
    inp, common, runs = make_input(tmp)
    out = os.path.join(tmp, "m.csv")
    args = mpi(2) + sweep_cmd(inp, "-v", "w", "4", "abc", "6", "-o", out, "-r", "y",
                              "-s", "x", "2", *sargs(common, ["w"]))
    # w = abc: the LAMMPS error ends the MPI job after point 1 (no C++ exceptions)
    p = subprocess.run(args, cwd=tmp, capture_output=True, text=True, env=clean_env(),
                       timeout=120)
    assert p.stdout.count("[1/3] w=4 ok") == 1                 # rank 0 alone reports
    if EXCEPTIONS:
        # LAMMPS 2023+: the error raises on every rank; the sweep records it, goes on,
        # and ends with a non-zero status for the failed point
        assert p.returncode != 0 and "done: 3 points run" in p.stdout + p.stderr
    else:
        assert p.returncode != 0
        assert [x["w"] for x in rows(out)] == ["4"]
        # restarted: the failed point is recorded from its log, the last one runs
        p = subprocess.run(args, cwd=tmp, capture_output=True, text=True, env=clean_env(),
                           timeout=120)
    r = rows(out)
    assert [x["w"] for x in r] == ["4", "abc", "6"], p.stdout + p.stderr
    assert [x["status"] for x in r] == ["ok", "failed", "ok"]
    assert "abc" in r[1]["error"]
    assert EXCEPTIONS or "recorded on restart" in r[1]["error"]
    assert float(r[2]["y"]) == pytest.approx(2 / 3, rel=1e-14)
    for x in (r[0], r[2]):
        assert "on 2 procs" in open(os.path.join(tmp, x["log"])).read()
    assert runs_of(runs) == ["2", "2"]      # `print append` writes on rank 0 only


@needs_mpi
def test_launcher_runs_each_point_on_mpi_ranks(tmp_path):
    tmp = str(tmp_path)
    inp, common, runs = make_input(tmp)
    out = os.path.join(tmp, "l.csv")
    p = subprocess.run(sweep_cmd(inp, "-v", "x", "5", "-o", out, "-r", "y", *sargs(common),
                                 "--launcher", " ".join(mpi(2))), cwd=tmp,
                       capture_output=True, text=True, env=clean_env(), timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    r = rows(out)
    assert r[0]["status"] == "ok" and float(r[0]["y"]) == pytest.approx(5 / 3, rel=1e-14)
    assert "on 2 procs" in open(os.path.join(tmp, r[0]["log"])).read()


def test_asph_styles_are_there(tmp_path):
    """The points run in an instance with ASPH-TRIBO's styles (asphtribo.lammps)."""
    pytest.importorskip("asphtribo")
    tmp = str(tmp_path)
    inp = os.path.join(tmp, "in.asph")
    with open(inp, "w") as f:
        f.write("units micro\natom_style asph\nregion b block 0 ${n} 0 2 0 2\n"
                "create_box 1 b\ncreate_atoms 1 single 0.5 0.5 0.5\n"
                "variable lx equal lx\n")
    out = os.path.join(tmp, "a.csv")
    S.run_sweep(inp, "n", [2, 3], out, results=["lx"], cwd=tmp, progress=False)
    r = rows(out)
    assert [x["status"] for x in r] == ["ok", "ok"], r
    assert [float(x["lx"]) for x in r] == [2.0, 3.0]


def test_help():
    p = subprocess.run(sweep_cmd("--help"), capture_output=True, text=True)
    assert p.returncode == 0 and "RESULT NAME value" in p.stdout and "mpirun" in p.stdout
