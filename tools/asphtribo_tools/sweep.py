"""Parameter sweeps: one LAMMPS input script, one run per value of an input variable.

Each point is ``lmp.file(input)`` in a fresh LAMMPS instance made with
``asphtribo.lammps(cmdargs=["-var", var, value, ...])`` (plain ``lammps.lammps`` when
ASPH-TRIBO's module is not importable), so the script sees ``${var}`` exactly as with
``lmp -var var value``. Variables set for every point: ``set_vars``.

Results (the ``results`` names), looked up after the script has ended, in this order:

1. ``NAME``: the LAMMPS variable NAME, evaluated as ``v_NAME`` in an equal-style
   formula (equal-style variables, or string/index variables holding a number), to
   the 15 significant digits with which LAMMPS passes a variable's value on. It must
   be evaluable between runs: a compute it uses must be current (use ``f_ID`` of a
   fix ave/time, or the thermo column ``v_NAME``).
2. a line ``RESULT NAME value`` in the point's log (``print "RESULT NAME ${x}"``).
3. the column NAME of the last row of the point's last thermo table (``Step``,
   ``Time``, ``v_mu``, ``c_fric[3]``, ...); names with a ``v_``/``c_``/``f_`` prefix
   are only looked up here.

A result not found is left empty and named in the row's ``error`` column.

CSV (one row per point, written and fsync'ed as soon as the point ends):

    point, <var>, status, <result 1>, ..., elapsed_s, log, error

``point`` is the value's 1-based position in the list, ``status`` one of ``ok``,
``failed`` (LAMMPS error or non-zero exit: ``error`` holds the first ERROR line),
``timeout``. ``log`` is the point's LAMMPS log (relative to the CSV's directory).

Resume: a value that already has a row is done; run again with the same arguments,
the sweep runs only the values without a row (a row cut short by a kill is removed).
``retry_failed`` runs failed/timed-out values again (their old rows are dropped).
The CSV's header must match (same variable and results) or the sweep refuses.

Isolation: Debian's LAMMPS ends the process on an error, so by default
(``isolate=True``) each point runs in a child process (``python3 -m
asphtribo_tools.sweep --worker``), optionally under an MPI launcher
(``launcher="mpirun -np 4"``): a failing point is recorded and the sweep goes on.
Started itself by ``mpirun -np N`` (N > 1), the sweep runs each point in-process on all
N ranks (rank 0 alone writes the CSV and the progress); a LAMMPS error then ends the
MPI job, and the rerun finds the ERROR line in that point's log, records it as failed
and goes on with the next point. The same holds with ``isolate=False``. (Rank 0
writes ``<log>.running`` before a point and removes it once the point's row is in
the CSV; only a point with such a marker and an ERROR in its log counts as failed
there, so old logs of another sweep do not.)
"""

import csv
import json
import os
import re
import shlex
import signal
import subprocess
import sys
import tempfile
import time

from . import analysis
from .common import child_env, first_error, fmt_exact

TMP_VAR = "__asph_sweep_value"
STATUSES = ("ok", "failed", "timeout")
_MPI_SIZE_VARS = ("OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS")
_MPI_RANK_VARS = ("OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK")


class SweepError(ValueError):
    pass


# ---------------------------------------------------------------------------- helpers

def mpi_world():
    """(rank, size) of the MPI job this process was started in, from the launcher's
    environment ((0, 1) when not under mpirun)."""
    size = 1
    for k in _MPI_SIZE_VARS[:2]:
        if os.environ.get(k):
            size = int(os.environ[k])
            break
    rank = 0
    for k in _MPI_RANK_VARS:
        if os.environ.get(k):
            rank = int(os.environ[k])
            break
    return rank, size


def _safe(s):
    return re.sub(r"[^A-Za-z0-9.+=-]", "_", str(s))[:80] or "_"


def log_name(var, value):
    return "log.%s_%s.lammps" % (_safe(var), _safe(value))


def header(var, results):
    return ["point", var, "status"] + list(results) + ["elapsed_s", "log", "error"]


def _read_text(path, limit=2_000_000):
    try:
        with open(path, errors="replace") as f:
            return f.read(limit)
    except OSError:
        return ""


class CsvStore:
    """The sweep's CSV: rows read at start, each new row appended, flushed, fsync'ed."""

    def __init__(self, path, columns, writer=True):
        self.path = path
        self.columns = columns
        self.writer = writer
        self.rows = []
        if os.path.exists(path) and os.path.getsize(path) > 0:
            with open(path, "rb") as f:
                raw = f.read()
            # a row cut short by a kill (no final newline) is not a row
            cut = raw.rfind(b"\n") + 1
            text = raw[:cut].decode("utf-8", "replace")
            if writer and cut < len(raw):
                with open(path, "r+b") as f:
                    f.truncate(cut)
                    f.flush()
                    os.fsync(f.fileno())
            rdr = csv.reader(text.splitlines())
            got = next(rdr, None)
            if got is None:
                if writer:
                    self._write_header()
            elif got != columns:
                raise SweepError(
                    "%s has columns %s, this sweep writes %s: use another CSV file (or "
                    "the same variable and results)" % (path, ",".join(got),
                                                        ",".join(columns)))
            else:
                self.rows = [dict(zip(columns, r)) for r in rdr if r]
        elif writer:
            d = os.path.dirname(os.path.abspath(path))
            os.makedirs(d, exist_ok=True)
            self._write_header()

    def _write_header(self):
        with open(self.path, "w", newline="") as f:
            csv.writer(f).writerow(self.columns)
            f.flush()
            os.fsync(f.fileno())

    def append(self, row):
        self.rows.append(row)
        if not self.writer:
            return
        with open(self.path, "a", newline="") as f:
            csv.writer(f).writerow([fmt_exact(row.get(c)) for c in self.columns])
            f.flush()
            os.fsync(f.fileno())

    def drop(self, keys, var):
        """Remove the rows of these values (rewritten atomically)."""
        self.rows = [r for r in self.rows if r[var] not in keys]
        if not self.writer:
            return
        d = os.path.dirname(os.path.abspath(self.path))
        fd, tmp = tempfile.mkstemp(dir=d, prefix=".sweep-", suffix=".csv")
        with os.fdopen(fd, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(self.columns)
            for r in self.rows:
                w.writerow([r.get(c, "") for c in self.columns])
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, self.path)


# ---------------------------------------------------------------------------- one point

def _make_lammps(cmdargs):
    try:
        import asphtribo
        return asphtribo.lammps(cmdargs=cmdargs)
    except ImportError as e:
        print("asph-sweep: WARNING: no ASPH-TRIBO module (%s); plain LAMMPS, without the "
              "package's styles" % e, file=sys.stderr, flush=True)
        from lammps import lammps
        return lammps(cmdargs=cmdargs)


def lammps_cmdargs(var, value, set_vars, log, extra=()):
    args = ["-log", log, "-screen", "none", "-nocite"]
    for k, v in list(set_vars) + [(var, value)]:
        args += ["-var", str(k), str(v)]
    return args + list(extra)


def run_point_inprocess(input, var, value, set_vars, log, results, extra=()):
    """Run one point in this process (all MPI ranks call it). Returns (rank, values):
    {name: float} for the results found as LAMMPS variables."""
    lmp = _make_lammps(lammps_cmdargs(var, value, set_vars, log, extra))
    rank = lmp.extract_setting("world_rank")
    lmp.file(input)
    vals = {}
    for name in results:
        if name[:2] in ("v_", "c_", "f_") or not lmp.has_id("variable", name):
            continue
        lmp.command("variable %s equal v_%s" % (TMP_VAR, name))
        vals[name] = lmp.extract_variable(TMP_VAR)
        lmp.command("variable %s delete" % TMP_VAR)
    lmp.close()
    return rank, vals


def worker_main(spec_path):
    """Entry of a child process: run the point described in the JSON file spec_path and
    write its variable values to spec['out'] (rank 0)."""
    with open(spec_path) as f:
        s = json.load(f)
    if s.get("cwd"):
        os.chdir(s["cwd"])
    rank, vals = run_point_inprocess(s["input"], s["var"], s["value"], s["set_vars"],
                                     s["log"], s["results"], s.get("extra", ()))
    if rank == 0:
        tmp = s["out"] + ".tmp"
        with open(tmp, "w") as f:
            json.dump({"values": vals}, f)
        os.replace(tmp, s["out"])
    return 0


def collect(log, results, vals):
    """Fill results not given as variables from the log: RESULT lines, then the last
    thermo row. Returns (values, missing names)."""
    out = dict(vals)
    need = [n for n in results if out.get(n) is None]
    if need and os.path.exists(log):
        res = analysis.result_lines(log)
        row = analysis.last_thermo_row(log)
        for n in need:
            if n in res and n[:2] not in ("v_", "c_", "f_"):
                out[n] = res[n]
            elif n in row:
                out[n] = row[n]
    return out, [n for n in results if out.get(n) is None]


# ---------------------------------------------------------------------------- the sweep

def run_sweep(input, var, values, csv, results=(), set_vars=None, logdir=None,
              isolate=True, launcher=None, cwd=None, timeout=None, retry_failed=False,
              progress=True, extra_args=(), out=None):
    """Run `input` once per value of variable `var`; rows to the CSV file `csv`.

    input: LAMMPS input script. values: list of values (strings or numbers; unique).
    results: names to record per point (module doc). set_vars: {name: value} (or
    pairs) passed to every point. logdir: per-point logs (default <csv stem>.logs).
    isolate: each point in a child process (True; forced off when this process is one
    of several MPI ranks). launcher: command prefix for the child, e.g. "mpirun -np 4".
    cwd: working directory of the runs (default: the current one). timeout: seconds per
    point (isolate only). retry_failed: run failed/timeout points again.
    extra_args: more LAMMPS command-line arguments. Returns the CSV's rows (rank 0;
    other ranks: the rows they know of)."""
    out = out or sys.stdout
    values, results, set_vars = _checked_args(var, values, results, set_vars)
    input = os.path.abspath(input)
    if not os.path.isfile(input):
        raise SweepError("input script %s not found" % input)
    csv = os.path.abspath(csv)
    logdir = os.path.abspath(logdir or os.path.splitext(csv)[0] + ".logs")
    cwd = os.path.abspath(cwd or os.getcwd())
    rank, size = mpi_world()
    if size > 1 and launcher:
        raise SweepError("started by mpirun with %d ranks and given a launcher: use one "
                         "or the other" % size)
    inproc = (size > 1) or not isolate
    writer = rank == 0
    say = (lambda msg: (print("asph-sweep: " + msg, file=out, flush=True))) if (
        writer and progress) else (lambda msg: None)
    if writer:
        os.makedirs(logdir, exist_ok=True)
    store = CsvStore(csv, header(var, results), writer=writer)
    csvdir = os.path.dirname(csv)

    def rel(p):
        return os.path.relpath(p, csvdir)

    if retry_failed:
        store.drop({r[var] for r in store.rows if r["status"] != "ok"}, var)
    else:
        _record_ended_points(store, var, values, logdir, rel, say)
    done = {r[var] for r in store.rows}
    todo = [(k, v) for k, v in enumerate(values) if v not in done]
    say("%s: %d points, %d already in %s, %d to run%s" % (
        os.path.basename(input), len(values), len(values) - len(todo),
        os.path.basename(csv), len(todo),
        (" (%d MPI ranks, in-process)" % size) if size > 1 else
        (" (in-process)" if inproc else
         " (each in a child process%s)" % (" under '%s'" % launcher if launcher else ""))))
    t_start = time.time()
    for ran, (k, v) in enumerate(todo, 1):
        lp = os.path.join(logdir, log_name(var, v))
        say("[%d/%d] %s=%s running" % (k + 1, len(values), var, v))
        t0 = time.time()
        row = {"point": k + 1, var: v, "log": rel(lp)}
        if writer:
            with open(lp + ".running", "w") as f:
                f.write("%s\n" % csv)
        if inproc:
            vals, status, err = _run_here(input, var, v, set_vars, lp, results,
                                          extra_args, cwd)
        else:
            vals, status, err = _run_child(input, var, v, set_vars, lp, results,
                                           extra_args, launcher, cwd, timeout)
        elapsed = time.time() - t0
        if not writer:
            row.update({"status": status})
            store.rows.append(row)
            continue
        vals, err = _store_point(store, row, results, lp, vals, status, err, elapsed)
        eta = (time.time() - t_start) / ran * (len(todo) - ran)
        shown = ", ".join("%s=%s" % (n, fmt_exact(vals.get(n))) for n in results[:4])
        say("[%d/%d] %s=%s %s in %.1f s%s%s | elapsed %.1f s, ETA %.1f s" % (
            k + 1, len(values), var, v, status, elapsed,
            (": " + shown) if shown and status == "ok" else "",
            (" (" + err + ")") if err else "", time.time() - t_start, eta))
    say("done: %d points run, %s" % (len(todo), csv))
    return store.rows


def _store_point(store, row, results, log, vals, status, err, elapsed):
    """The point's row, with the results not given as variables read from its `log`,
    into the CSV; its marker removed. Returns (values, error)."""
    vals, missing = collect(log, results, vals) if status == "ok" else (vals, [])
    if missing and not err:
        err = "no value for: " + ", ".join(missing)
    row.update({n: vals.get(n) for n in results})
    row.update({"status": status, "elapsed_s": round(elapsed, 3), "error": err})
    store.append(row)
    try:
        os.remove(log + ".running")
    except OSError:
        pass
    return vals, err


def _checked_args(var, values, results, set_vars):
    """values and results as lists of strings, set_vars as (name, value) pairs;
    SweepError for repeated values, values that share a log name, bad result names."""
    values = [str(v) for v in values]
    results = [str(r) for r in results]
    if not values:
        raise SweepError("no values to sweep")
    dup = sorted({v for v in values if values.count(v) > 1})
    if dup:
        raise SweepError("values repeated: %s" % ", ".join(dup))
    names = {}
    for v in values:
        names.setdefault(log_name(var, v), []).append(v)
    clash = [vs for vs in names.values() if len(vs) > 1]
    if clash:
        raise SweepError("values %s would share one log file name: make them differ in "
                         "letters, digits or . + = -" % " and ".join(clash[0]))
    bad = [n for n in results if n in ("point", var, "status", "elapsed_s", "log", "error")
           or not n]
    if bad or len(set(results)) != len(results):
        raise SweepError("results %s: names must be unique and not a CSV column of the "
                         "sweep itself" % results)
    set_vars = list(set_vars.items()) if isinstance(set_vars, dict) else list(set_vars or [])
    return values, results, set_vars


def _record_ended_points(store, var, values, logdir, rel, say):
    """A point whose run ended the process (in-process modes) left its marker (written
    before the run, removed once its row is in the CSV) and an ERROR in its log: its
    row, as failed. The markers are left in place: every MPI rank must see them."""
    done = {r[var] for r in store.rows}
    for k, v in enumerate(values):
        lp = os.path.join(logdir, log_name(var, v))
        if v in done or not os.path.exists(lp + ".running") or not os.path.exists(lp):
            continue
        err = first_error(lp)
        if err:
            store.append({"point": k + 1, var: v, "status": "failed", "log": rel(lp),
                          "error": err + " (recorded on restart)"})
            say("[%d/%d] %s=%s failed in an earlier attempt: %s" %
                (k + 1, len(values), var, v, err))


def _run_here(input, var, value, set_vars, log, results, extra, cwd):
    """One point in this process, in `cwd`. Returns (values, status, error)."""
    prev = os.getcwd()
    os.chdir(cwd)
    try:
        _, vals = run_point_inprocess(input, var, value, set_vars, log, results, extra)
        return vals, "ok", ""
    except Exception as e:  # a LAMMPS built with exceptions raises
        return {}, "failed", "%s: %s" % (type(e).__name__, e)
    finally:
        os.chdir(prev)


def _die_with_parent_of(parent):
    """preexec_fn for a child of `parent` (pid): SIGKILL when the parent (the sweep)
    dies (Linux), and no start at all if it died already, between fork and here."""
    def f():
        try:
            import ctypes
            ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
        except Exception:
            pass
        if os.getppid() != parent:
            os._exit(1)
    return f


def _stop(p, grace=5.0):
    """End a child: SIGTERM (an MPI launcher passes it on to its ranks), then SIGKILL."""
    if p.poll() is None:
        p.terminate()
        try:
            p.wait(timeout=grace)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


def _run_child(input, var, value, set_vars, log, results, extra, launcher, cwd, timeout):
    """One point in a child process. Returns (values, status, error)."""
    with tempfile.TemporaryDirectory(prefix="asph-sweep-") as tmp:
        spec = {"input": input, "var": var, "value": value, "set_vars": set_vars,
                "log": log, "results": results, "out": os.path.join(tmp, "out.json"),
                "cwd": cwd, "extra": list(extra)}
        sp = os.path.join(tmp, "spec.json")
        with open(sp, "w") as f:
            json.dump(spec, f)
        cmd = (shlex.split(launcher) if launcher else []) + [
            sys.executable, "-m", "asphtribo_tools.sweep", "--worker", sp]
        outp = log + ".out"
        with open(outp, "w") as fo:
            # the child stays in the sweep's process group (Ctrl-C, kill of the group
            # take it along) and is killed when the sweep dies (PR_SET_PDEATHSIG)
            p = subprocess.Popen(cmd, cwd=cwd, env=child_env(tools_path=True), stdout=fo,
                                 stderr=subprocess.STDOUT,
                                 preexec_fn=_die_with_parent_of(os.getpid()))
            try:
                rc = p.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                _stop(p)
                return {}, "timeout", "killed after %g s" % timeout
            except BaseException:
                _stop(p)
                raise
        text = _read_text(outp)
        if rc == 0 and os.path.exists(spec["out"]):
            with open(spec["out"]) as f:
                vals = json.load(f)["values"]
            if not text.strip():
                os.remove(outp)
            return vals, "ok", ""
        err = first_error(log, outp) or (
            "exit code %d%s: %s" % (rc, " (the script ended the process, e.g. by quit, "
                                    "before its results were read)" if rc == 0 else "",
                                    " | ".join(text.strip().splitlines()[-3:])))
        return {}, "failed", err


# ---------------------------------------------------------------------------- CLI

def _values(a):
    vals = list(a.values or [])
    if a.values_file:
        with open(a.values_file) as f:
            vals += [w for line in f for w in line.split("#")[0].split()]
    if a.range:
        start, stop, step = a.range
        n = int(round((stop - start) / step)) + 1
        vals += ["%.10g" % (start + i * step) for i in range(n)]
    return vals


def main(argv=None):
    import argparse

    from . import add_version

    argv = sys.argv[1:] if argv is None else argv
    if len(argv) == 2 and argv[0] == "--worker":
        return worker_main(argv[1])
    ap = argparse.ArgumentParser(
        prog="asph-sweep",
        description="Run a LAMMPS input once per value of one input variable "
        "(as lmp -var NAME VALUE), through the lammps Python module with ASPH-TRIBO's "
        "styles; record chosen results per point in a CSV, at once (fsync). Killed and "
        "started again with the same arguments, it runs only the points not yet in the "
        "CSV. Each point runs in a child process (a LAMMPS error fails that point, not "
        "the sweep); under 'mpirun -np N' every point runs on all N ranks in-process.",
        epilog="Results (-r NAME): the LAMMPS variable NAME (equal-style) at the end of the "
        "script; else a log line 'RESULT NAME value'; else column NAME of the last thermo "
        "row (v_x, c_id[i], Step, ...).\nCSV columns: point, VAR, status (ok|failed|"
        "timeout), results..., elapsed_s, log, error.\n\n"
        "Examples (in examples/load and examples/sinusoidal):\n"
        "  asph-sweep in.load -v load 5000 20000 80000 -r 'c_fric[3]' -o load.csv "
        "--cwd ../smooth --launcher 'mpirun -np 2'\n"
        "  asph-sweep in.sinusoidal -v N_am --range 1 3 1 -r 'c_fric[3]' -o amp.csv "
        "--launcher 'mpirun -np 2'\n"
        "  mpirun -np 2 asph-sweep in.load -v load 5000 80000 -r 'c_fric[3]' -o load.csv "
        "--cwd ../smooth\n\nExit status: 0 every point ok, 1 some point failed or "
        "timed out, 2 bad arguments.\nSee doc/tools.md.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    add_version(ap)
    ap.add_argument("input", help="LAMMPS input script")
    ap.add_argument("-v", "--var", nargs="+", required=True, metavar=("NAME", "VALUE"),
                    help="the variable and its values: -v NAME V1 V2 ...")
    ap.add_argument("--range", nargs=3, type=float, metavar=("START", "STOP", "STEP"),
                    help="values START, START+STEP, ..., STOP (added to those of -v)")
    ap.add_argument("--values-file", help="more values, whitespace separated")
    ap.add_argument("-r", "--result", action="append", default=[], metavar="NAME",
                    help="a result to record (repeat, or comma-separated)")
    ap.add_argument("-s", "--set", nargs=2, action="append", default=[],
                    metavar=("NAME", "VALUE"), help="a variable set for every point")
    ap.add_argument("-o", "--csv", required=True, help="CSV file (created or resumed)")
    ap.add_argument("--logdir", help="per-point logs (default: CSV stem + .logs)")
    ap.add_argument("--launcher", help="run each child under this, e.g. 'mpirun -np 4'")
    ap.add_argument("--in-process", action="store_true",
                    help="run the points in this process (no isolation: a LAMMPS error "
                    "ends the sweep; the rerun records it and goes on)")
    ap.add_argument("--cwd", help="working directory of the runs (default: current)")
    ap.add_argument("--timeout", type=float, help="seconds per point (child processes)")
    ap.add_argument("--retry-failed", action="store_true",
                    help="run failed and timed-out points again")
    ap.add_argument("-q", "--quiet", action="store_true", help="no progress lines")
    ap.add_argument("--lammps-arg", action="append", default=[],
                    help="one more LAMMPS command-line argument (repeatable; write "
                    "--lammps-arg=-echo for one that starts with '-')")
    a = ap.parse_args(argv)
    var, vals = a.var[0], a.var[1:]
    a.values = vals
    results = [n for r in a.result for n in r.split(",") if n]
    try:
        rows = run_sweep(a.input, var, _values(a), a.csv, results=results,
                         set_vars=a.set, logdir=a.logdir, isolate=not a.in_process,
                         launcher=a.launcher, cwd=a.cwd, timeout=a.timeout,
                         retry_failed=a.retry_failed, progress=not a.quiet,
                         extra_args=a.lammps_arg)
    except (SweepError, OSError) as e:
        print("asph-sweep: error: %s" % e, file=sys.stderr)
        return 2
    failed = [r for r in rows if r.get("status") != "ok"]
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
