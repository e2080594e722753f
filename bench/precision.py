#!/usr/bin/python3
"""What pair_style asph's `precision mixed` costs in accuracy: the physics tests that
print their errors (unittest/physics: momentum drift, energy error and its dt^2
scaling, the affine velocity gradient and continuity, uniform compression, the
rigid rotation of S and G, the integrator's order, the pair rates against the
model's equations), run once with each precision (the tests' own precision parameter,
and ASPHTRIBO_TEST_PRECISION for the tests without one: unittest/asph_testutil.py),
their printed numbers side by side, and which tests pass.

    bench/precision.py BUILD_DIR [--tests FILES] [--friction US] [--np N]
                                               (run on purpose, not by ctest)

BUILD_DIR is the package's CMake build tree (its python/ and lmp_asph). Mixed
precision is expected to fail the tests that compare two runs or two code paths to
1e-10 or closer (ranks, threads, restart on other ranks, the loop against a numpy sum):
those differ at float round-off (about 1e-7 per pair), not at double's.

--friction US (default 0.4; 0: skip): the friction reading of examples/smooth
(paper-numbers, 284 nN: the paper's load per particle) slid US microseconds on N ranks
in each precision; the steady mu, F_nor and stick/slip of both, and the largest
difference of mu and F_nor step by step."""

import argparse
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.realpath(__file__))
SRC = os.path.dirname(HERE)
TESTS = ["physics/test_conservation.py", "physics/test_kinematics.py",
         "physics/test_shear_wave.py",
         "physics/test_integrator.py", "physics/test_pair_reference.py",
         "physics/test_parallel.py", "physics/test_threads.py"]


def run(build, prec, tests):
    env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_"))}
    env.update(ASPHTRIBO_TEST_PRECISION=prec, OMP_NUM_THREADS="1",
               OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1",
               ASPHTRIBO_LMP_ASPH=os.path.join(build, "lmp_asph"),
               ASPHTRIBO_PLUGIN=os.path.join(build, "asphtriboplugin.so"),
               ASPHTRIBO_SOURCE=SRC, ASPHTRIBO_BUILD=build,
               PYTHONPATH=":".join([os.path.join(build, "python"), os.path.join(SRC, "tools"),
                                    os.path.join(SRC, "unittest")]))
    cmd = [sys.executable, "-m", "pytest", "-s", "-v", "-p", "no:cacheprovider"] + \
        [os.path.join(SRC, "unittest", t) for t in tests]
    out = subprocess.run(cmd, cwd=build, env=env, capture_output=True, text=True).stdout
    # "path::test ... PASSED/FAILED" lines (with -s -v a test's printed numbers follow
    # its name on that line and the next ones), up to pytest's failure report
    metrics, results, name = {}, {}, None
    for line in out.splitlines():
        if line.startswith("=") and ("FAILURES" in line or "short test summary" in line):
            break
        m = re.match(r"\S+::(\S+)\s?(.*)$", line)
        if m:
            name, line = m.group(1), m.group(2)
        r = re.search(r"\s*(PASSED|FAILED|SKIPPED|ERROR)(\s+\[.*\])?$", line)
        if r and name:
            results[name] = r.group(1)
            line = line[:r.start()]
        if name and line.strip() and re.search(r"\d", line) and not line.startswith("="):
            metrics.setdefault(name, []).append(line.strip())
    return metrics, results


def friction(build, prec, us, np_, work):
    """The examples/smooth paper-numbers reading slid `us` us; its log's path."""
    sys.path.insert(0, os.path.join(SRC, "unittest"))
    os.environ.update(ASPHTRIBO_LMP_ASPH=os.path.join(build, "lmp_asph"),
                      ASPHTRIBO_SOURCE=SRC, ASPHTRIBO_BUILD=build, OMP_NUM_THREADS="1")
    from asph_testutil import run_smooth_example
    # (examples/common's switch -var precision, which sets the keyword)
    return run_smooth_example(os.path.join(work, prec), ("reading", "paper-numbers", "load",
                              284, "slide", us, "rsteps", 0, "precision", prec), np=np_,
                              timeout=7200)


def friction_table(build, us, np_):
    import tempfile
    import numpy as np
    sys.path.insert(0, os.path.join(SRC, "tools"))
    from asphtribo_tools.analysis import friction_analysis, load_series
    work = tempfile.mkdtemp(prefix="asph-precision-")
    logs = {p: friction(build, p, us, np_, work) for p in ("double", "mixed")}
    series = {p: load_series(logs[p]) for p in logs}
    res = {p: friction_analysis(series[p]) for p in logs}
    print("\n## Friction: examples/smooth, paper-numbers, 284 nN, %g us on %d ranks\n"
          % (us, np_))
    print("(logs in %s)\n" % work)
    print("| | mu mean | mu min | mu max | F_nor mean | stick/slip | steady samples |")
    print("|---|---|---|---|---|---|---|")
    for p in logs:
        r = res[p]
        print("| %s | %.5f | %.5f | %.5f | %.6g | %.3f | %d |" % (
            p, r["mu"]["mean"], r["mu"]["min"], r["mu"]["max"], r["fnor"]["mean"],
            r["stick_slip"]["ratio"], r["n_steady"]))
    d, m = res["double"], res["mixed"]
    print("| mixed - double, relative | %.2e | %.2e | %.2e | %.2e | %+.3f | |" % tuple(
        [(m["mu"][k] - d["mu"][k]) / d["mu"][k] for k in ("mean", "min", "max")] +
        [(m["fnor"]["mean"] - d["fnor"]["mean"]) / d["fnor"]["mean"],
         m["stick_slip"]["ratio"] - d["stick_slip"]["ratio"]]))
    cols = [c for c in series["double"] if c in series["mixed"]]
    n = min(len(series["double"][cols[0]]), len(series["mixed"][cols[0]]))
    for c in cols:
        if c.lower() in ("step", "time", "elapsed", "cpu", "tpcpu", "spcpu", "cpuremain"):
            continue
        a, b = series["double"][c][:n], series["mixed"][c][:n]
        scale = np.nanmax(np.abs(a))
        if scale > 0:
            print("- %s: largest step-by-step difference %.3g (%.2e of its largest value)"
                  % (c, np.nanmax(np.abs(a - b)), np.nanmax(np.abs(a - b)) / scale))


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("build")
    ap.add_argument("--tests", nargs="*", default=TESTS, help="test files under unittest/")
    ap.add_argument("--friction", type=float, default=0.4, metavar="US")
    ap.add_argument("--np", type=int, default=2)
    a = ap.parse_args()
    build = os.path.abspath(a.build)
    if not a.tests:
        friction_table(build, a.friction, a.np)
        return
    res = {p: run(build, p, a.tests) for p in ("double", "mixed")}
    print("# pair_style asph: precision double and mixed on the physics tests\n")
    print("## The tests' own numbers\n")
    md, mm = res["double"][0], res["mixed"][0]
    print("| test | double | mixed |\n|---|---|---|")
    for name in list(md) + [n for n in mm if n not in md]:
        print("| %s | %s | %s |" % (name, "; ".join(md.get(name, [])),
                                    "; ".join(mm.get(name, []))))
    print("\n## Pass / fail\n")
    rd, rm = res["double"][1], res["mixed"][1]
    print("| test | double | mixed |\n|---|---|---|")
    for name in rd:
        print("| %s | %s | %s |" % (name, rd[name], rm.get(name, "")))
    nd = sum(v == "PASSED" for v in rd.values())
    nm = sum(v == "PASSED" for v in rm.values())
    print("\ndouble: %d of %d passed; mixed: %d of %d passed" % (nd, len(rd), nm, len(rm)))
    if a.friction > 0:
        friction_table(build, a.friction, a.np)


if __name__ == "__main__":
    main()
