#!/usr/bin/python3
"""ASPH-TRIBO benchmark suite (run on purpose, not by ctest). See doc/performance.md.

    bench/run.py BUILD_DIR [--quick] [--lmp PATH] [--skip pair,paper,scaling] [--out DIR]

BUILD_DIR is the package's CMake build tree (asphtriboplugin.so, lmp_asph). The
reference LAMMPS (Debian's source with SPH + MACHDYN + PLUGIN, Release) is built by
bench/build-reference-lammps.sh BUILD_DIR if needed (cached), or given with --lmp.
All cases run in that one lmp binary; pair_style asph is loaded into it as a plugin,
so the three pair styles share compiler (flags: CMake Release, -O3 -DNDEBUG, no
-march) and LAMMPS build. Cases are interleaved (rep loop outside) so that a
varying load on the machine hits them alike; the table gives the minimum over reps.
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.realpath(__file__))
SRC = os.path.dirname(HERE)

# CG alpha-SiO2 cell, doc/model.md section 9: l_a = (0.7374,0,0), l_b = (-0.3687,0.7374,0),
# l_c = (0,0,0.7373) um; as an orthogonal lattice with a 2-site basis (same sites).
LA, LB, LC, MASS, RHO = 0.7374, 0.7374, 0.7373, 1.061, 2.648
SHEAR = 4.691e7


def env_clean(threads=None):
    """the environment of a run: OMP_NUM_THREADS = threads (the reference LAMMPS is built
    with OpenMP, so that it sets LAMMPS' thread count, which pair asph takes)"""
    keep = ("OMPI_ALLOW_RUN_AS_ROOT", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM",
            "OMPI_MCA_rmaps_base_oversubscribe")
    env = {k: v for k, v in os.environ.items()
           if k in keep or not k.startswith(("OMPI_", "PMIX_", "OPAL_", "PRTE_"))}
    env.pop("OMP_NUM_THREADS", None)
    if threads:
        env["OMP_NUM_THREADS"] = str(threads)
    return env


def with_isa(script, isa):
    """pair asph's vector loop (keyword isa) in an input; None: the default, auto"""
    if not isa:
        return script
    return re.sub(r"^(pair_style\s+(hybrid\S*\s+)?asph) ", r"\1 isa %s " % isa, script,
                  flags=re.M)


def run_lmp(lmp, script, workdir, name, np_=1, threads=None, timeout=3600, isa=None):
    """Run an input (with pair asph's keyword isa if given); returns (log text, max RSS
    of the process in MiB, wall s); the CPU time (user + sys, the process and its
    children, so all ranks and threads) of the last call is in run_lmp.cpu."""
    script = with_isa(script, isa)
    path = os.path.join(workdir, "in." + name)
    log = os.path.join(workdir, "log." + name)
    with open(path, "w") as f:
        f.write(script)
    cmd = [lmp, "-in", path, "-log", log, "-screen", "none", "-nocite"]
    if np_ > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(np_)] + cmd
    t0 = time.time()
    p = subprocess.Popen(cmd, cwd=workdir, env=env_clean(threads), stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT)
    out = p.stdout.read().decode(errors="replace")
    _, status, ru = os.wait4(p.pid, 0)
    p.returncode = status
    wall = time.time() - t0
    run_lmp.cpu = ru.ru_utime + ru.ru_stime
    text = open(log).read() if os.path.exists(log) else ""
    if status != 0 or "ERROR" in text:
        sys.exit("benchmark run %s failed (see %s):\n%s\n%s" % (name, log, out[-2000:],
                                                                 text[-2000:]))
    return text, ru.ru_maxrss / 1024.0, wall


def timing(text, what):
    """avg seconds of a section of the last run's MPI task timing breakdown"""
    m = re.findall(r"^%s\s*\|\s*(\S+)\s*\|\s*(\S+)\s*\|\s*(\S+)" % what, text, re.M)
    return float(m[-1][1]) if m else float("nan")


def loop_time(text):
    m = re.findall(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps", text, re.M)
    return float(m[-1][0]), int(m[-1][2])


def rank_memory(text):
    m = re.findall(r"Per MPI rank memory allocation \(min/avg/max\) = \S+ \| \S+ \| (\S+) Mbytes",
                   text)
    return float(m[-1]) if m else float("nan")


# ---------------------------------------------------------------- case 1: pair cost

def slab_lines(nx, ny, nz):
    """the slab: nx columns, ny rows (ny even), nz layers; periodic x, y"""
    assert ny % 2 == 0
    return f"""lattice custom 1.0 a1 {LA} 0 0 a2 0 {2 * LB} 0 a3 0 0 {LC} &
        basis 0 0 0 basis 0.5 0.5 0
region box block 0 {nx} 0 {ny // 2} -3 {nz + 2}
region slab block 0 {nx} 0 {ny // 2} -0.01 {nz - 0.99}
"""


def slab_positions(nx, ny, nz):
    i, j, k = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    x = i * LA + 0.5 * LA * (j % 2)
    return np.stack([x.ravel(), (j * LB).ravel(), (k * LC).ravel()], axis=1), \
        np.array([nx * LA, ny * LB])


def count_pairs(pos, box, cut):
    """pairs within cut, over the periodic images in x and y (as LAMMPS' ghosts). The
    slab is a whole number of primitive cells in x and y, so all sites of one layer are
    equivalent: count the neighbours of one site per layer, times the sites per layer."""
    c2 = cut * cut
    na, nb = int(np.ceil(cut / box[0])), int(np.ceil(cut / box[1]))
    images = np.concatenate([pos + np.array([a * box[0], b * box[1], 0.0])
                             for a in range(-na, na + 1) for b in range(-nb, nb + 1)])
    total = 0
    for z in np.unique(pos[:, 2]):
        layer = np.flatnonzero(pos[:, 2] == z)
        d = ((images - pos[layer[0]]) ** 2).sum(-1)
        total += (int((d < c2).sum()) - 1) * len(layer)    # minus the site itself
    return total // 2


PAIR_STEPS = 3


def pair_input(style, geo, cut, plugin, steps):
    nx, ny, nz = geo
    common = f"""units micro
dimension 3
boundary p p f
newton on
atom_modify map array
comm_modify vel yes cutoff {cut + 1.0}
"""
    vel = """variable vx atom 1.0*(random(-1,1,4711)+0.0)
variable vy atom 1.0*(random(-1,1,4713)+0.0)
variable vz atom 1.0*(random(-1,1,4715)+0.0)
velocity all set v_vx v_vy v_vz
"""
    run = f"""neighbor 0.1 bin
neigh_modify delay 0 every 1000 check no one 50000 page 1000000
thermo_style custom step
run {steps}
"""
    if style == "asph":
        return common.replace("units micro", f"plugin load {plugin}\nunits micro") + \
            "atom_style asph\n" + slab_lines(nx, ny, nz) + f"""create_box 1 box
create_atoms 1 region slab
mass 1 {MASS}
asph_shape all 0.2 0.2 0.05 0 0 0 rho {RHO} u 1.0e5
{vel}pair_style asph shear {SHEAR}
pair_coeff * * {cut}
fix int all asph
timestep 1e-6
{run}"""
    if style == "sph":
        return common + "atom_style sph\n" + slab_lines(nx, ny, nz) + f"""create_box 1 box
create_atoms 1 region slab
mass 1 {MASS}
set group all sph/rho {RHO}
set group all sph/e 1.0e5
{vel}pair_style sph/idealgas
pair_coeff * * 0.1 {cut}
fix int all sph
timestep 1e-6
{run}"""
    if style == "ulsph":
        # minimal MACHDYN set-up (examples/PACKAGES/machdyn): kernel radius h = r_i + r_j =
        # diameter, cutoff = 2 max radius; linear EOS + linear elastic strength
        return common + "atom_style smd\n" + slab_lines(nx, ny, nz) + f"""create_box 1 box
create_atoms 1 region slab
set group all smd/contact/radius {LA / 2}
set group all volume {LA * LB * LC}
set group all smd/mass/density {RHO}
set group all diameter {cut}
{vel}pair_style smd/ulsph *DENSITY_CONTINUITY *VELOCITY_GRADIENT *NO_GRADIENT_CORRECTION
pair_coeff 1 1 *COMMON {RHO} 5000.0 0.06 1.0 0.0 *EOS_LINEAR *STRENGTH_LINEAR {SHEAR} *END
fix int all smd/integrate_ulsph
timestep 1e-6
{run}"""
    raise ValueError(style)


def bench_pair(lmp, plugin, work, quick, reps, extra_plugins=(), isas=(), native_lmp=None):
    geo = (24, 24, 10) if quick else (40, 40, 10)
    cuts = (8.0,) if quick else (8.0, 16.0)
    pos, box = slab_positions(*geo)
    # (label, plugin, ISA of pair asph's vector loop: None = the widest the CPU has, lmp)
    # asph{ISA} / asph{ISA,mixed}: the loop for that ISA, in double or mixed precision
    styles = [("asph", plugin, None, lmp)] + [("asph{%s}" % i.lstrip(","), plugin, i, lmp) for i in isas] \
        + [("asph[%s]" % os.path.basename(p), p, None, lmp) for p in extra_plugins] \
        + [("sph", None, None, lmp)] \
        + ([("sph(native)", None, None, native_lmp)] if native_lmp else []) \
        + [("ulsph", None, None, lmp)]
    ref = "sph(native)" if native_lmp else "sph"
    lanes = {}
    npairs = {c: count_pairs(pos, box, c) for c in cuts}
    best = {}
    for rep in range(reps):
        for cut in cuts:
            for label, plug, isa, exe in styles:
                style = re.split(r"[\[{(]", label)[0]
                name = "pair_%s_%g_%d" % (re.sub(r"\W", "", label), cut, rep)
                isa_, _, prec = (isa or "").partition(",")
                inp = pair_input(style, geo, cut, plug, PAIR_STEPS)
                if prec:
                    inp = inp.replace("pair_style asph ", "pair_style asph precision %s " % prec)
                text, rss, _ = run_lmp(exe, inp, work, name, isa=isa_ or None)
                m = re.search(r"(\S+)% of the lanes evaluated hold a pair within the cutoff", text)
                loop = re.search(r"(?:pair_style asph: |cutoff; )vector loop: (\w+)", text)
                if m and loop:
                    lanes[(label, cut)] = (float(m.group(1)), loop.group(1))
                t = timing(text, "Pair") / PAIR_STEPS
                if style == "asph":    # cross-check of the pair count with the pair's own
                    m = re.search(r"mean neighbours per atom: (\S+) within", text)
                    if m:
                        own = float(m.group(1)) * len(pos) / 2
                        if abs(own - npairs[cut]) > 1e-3 * npairs[cut]:
                            print("warning: pair count %g (numpy) vs %g (pair asph)" %
                                  (npairs[cut], own))
                key = (label, cut)
                best[key] = min(best.get(key, float("inf")), t)
    print("\n## Pair cost: %d particles (%d x %d x %d CG alpha-SiO2 cells), 1 rank, 1 thread"
          % ((len(pos),) + geo))
    print("ns per pair within the cutoff (pairs counted with numpy over the periodic images);"
          " min over %d interleaved reps of %d steps\n" % (reps, PAIR_STEPS))
    print("| pair style | cutoff um | pairs | s/step | ns/pair | / sph/idealgas | %s/ smd/ulsph "
          "| asph: vector loop, lanes used |" % ("/ sph/idealgas -march=native | "
                                                  if native_lmp else ""))
    print("|---|---|---|---|---|---|---|---|" + ("---|" if native_lmp else ""))
    rows = {}
    for cut in cuts:
        for label, _, _, _ in styles:
            t = best[(label, cut)]
            ns = t / npairs[cut] * 1e9
            rows[(label, cut)] = ns
        for label, _, _, _ in styles:
            ns = rows[(label, cut)]
            ln = lanes.get((label, cut))
            nat = "%.2f | " % (ns / rows[(ref, cut)]) if native_lmp else ""
            print("| %s | %g | %.4g | %.3f | %.2f | %.2f | %s%.2f | %s |" %
                  (label, cut, npairs[cut], best[(label, cut)], ns,
                   ns / rows[("sph", cut)], nat, ns / rows[("ulsph", cut)],
                   "%s, %.1f %%" % (ln[1], ln[0]) if ln else ""))
    if native_lmp:
        print("\n(sph(native): sph/idealgas in the reference LAMMPS built with -O3 "
              "-march=native, bench/build-reference-lammps.sh BUILD native)")
    print("\n(asph{ISA}: the same plugin with pair_style asph ... isa ISA, the loop compiled for that "
          "instruction set; lanes used: the share of the vector lanes evaluated that hold a "
          "pair within the cutoff, from the pair's log)")
    return rows


# ---------------------------------------------------------------- case 2, 3: paper system

def paper_data(work, quick):
    base = os.path.join(work, "paper-quick" if quick else "paper")
    if not os.path.exists(base + ".data"):
        args = ["--slider", "12", "12", "5", "--substrate", "30", "24", "5"] if quick else []
        subprocess.run([sys.executable, os.path.join(SRC, "tools", "asph-build"), "-o",
                        base + ".data"] + args, check=True, stdout=subprocess.DEVNULL)
    return base


def paper_input(plugin, base, steps, cut=17.2, virial=False):
    pot = os.path.join(SRC, "potentials", "SiO2_alpha.asph")
    return f"""plugin load {plugin}
units micro
atom_style asph
atom_modify map array
boundary p p f
comm_modify vel yes
read_data {base}.data
include {base}.groups
asph_shape all 0.2 0.2 0.05 0 0 0 u 0
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes one 30000 page 600000
pair_style hybrid asph file {pot}
pair_coeff 1*3 4*5 none
pair_coeff 1*3 1*3 asph {cut}
pair_coeff 4*5 4*5 asph {cut}
fix int mobile asph cfl 0.3
velocity slider set 50 0 0
""" + ("""# the per-pair virial path of pair asph: the per-atom virial on every step
compute sa all stress/atom NULL virial
compute ss all reduce sum c_sa[1]
thermo_style custom step dt time c_ss
thermo 1
""" if virial else f"""thermo_style custom step dt time
thermo {steps}
""") + f"""run {steps}
# one more step with a forced re-neighbouring, for the cost of pair asph's cluster list
neigh_modify every 1 delay 0 check no
run 1
"""


PAPER_REPS = None    # --paper-reps


def bench_paper(lmp, plugin, work, quick, reps, extra=()):
    """extra: (ISA or None, precision) of more 2-thread cases"""
    base = paper_data(work, quick)
    steps = 3 if quick else 2
    reps = reps if quick else (PAPER_REPS or 1)    # the paper-size runs are long
    natoms = int(re.search(r"(\d+) atoms", open(base + ".data").read(2000)).group(1))
    # (label, ranks, threads, per-atom virial, the case its speed-up is relative to)
    one_l, vir_l = "1 rank, 1 thread", "1 rank, 1 thread, per-atom virial"
    cases = [(one_l, 1, 1, False, one_l), ("2 ranks", 2, 1, False, one_l),
             ("2 threads", 1, 2, False, one_l), (vir_l, 1, 1, True, vir_l),
             ("2 threads, per-atom virial", 1, 2, True, vir_l)]
    # (label: the ISA of the loop and the precision, after "|")
    cases += [("2 threads, %s|%s" % (i or "widest", p), 1, 2, False, "2 threads")
              for i, p in extra]
    res = {}
    for rep in range(reps):
        for label, np_, th, vir, _ in cases:
            isa, prec = None, ""
            if "|" in label:
                isa, _, prec = label.split(", ", 1)[1].partition("|")
                isa = None if isa == "widest" else isa
            inp = paper_input(plugin, base, steps, virial=vir)
            if prec and prec != "double":
                inp = inp.replace("pair_style hybrid asph ", "pair_style hybrid asph precision "
                                  "%s " % prec)
            text, rss, wall = run_lmp(lmp, inp, work, "paper_%d_%d_%d_%s_%d" % (
                np_, th, vir, re.sub(r"\W", "", label), rep), np_=np_, threads=th, isa=isa)
            first, second = text.split("Loop time of", 2)[1:3]
            first = "Loop time of" + first
            loop, n = loop_time(first)
            dt = float(re.findall(r"^\s*%d\s+(\S+)\s+\S+(\s+\S+)?\s*$" % n, text, re.M)[0][0])
            loop2, _ = loop_time("Loop time of" + second)
            r = dict(step=loop / n, pair=timing(first, "Pair") / n,
                     neigh=max(0.0, loop2 - loop / n), comm=timing(first, "Comm") / n,
                     mem=rank_memory(text), rss=rss, dt=dt, cpu=run_lmp.cpu, wall=wall)
            if label not in res or r["step"] < res[label]["step"]:
                res[label] = r
    one = res[one_l]
    print("\n## %s smooth system: %d particles, G = (0.2, 0.2, 0.05), cutoff 17.2 um, "
          "%d steps, min over %d interleaved reps" %
          ("Quick (small)" if quick else "Paper-size", natoms, steps, reps))
    print("\n| case | s/step | pair s/step | one re-neighbouring s | comm s/step | "
          "rank memory MiB | max RSS MiB | speed-up | CPU s (whole run) | CPU 1 / CPU N |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for label, _, _, _, ref in cases:
        r, o = res[label], res[ref]
        print("| %s | %.3f | %.3f | %.3f | %.3f | %.0f | %.0f | %.2f | %.1f | %.2f |" %
              (label, r["step"], r["pair"], r["neigh"], r["comm"], r["mem"], r["rss"],
               o["step"] / r["step"], r["cpu"], o["cpu"] / r["cpu"]))
    print("\n(speed-up: against the 1-rank, 1-thread case of the same path; the per-atom "
          "virial cases tally r f pair by pair in the vector loop, on every thread)")
    print("\n(one re-neighbouring: the step with a forced rebuild minus a plain step: LAMMPS' "
          "binning and exchange and pair asph's cluster list; pair asph requests no LAMMPS "
          "neighbour list, and the cross pairs are 'none', so LAMMPS builds none.)")
    print("\n(CPU 1 / CPU N: the work of the 1-rank run over that of the N-way run, all "
          "processes and threads; 1 = no parallel overhead, so an idle machine would give "
          "about N x that speed-up. MPI and OpenMP spin while they wait, which counts as "
          "work: a lower bound.)")
    nsteps = 0.8 / one["dt"]
    print("\nCFL dt of fix asph (cfl 0.3): %.4g us; 0.8 us of sliding = %.0f steps: "
          "projected %.1f h on 1 core, %.1f h on 2 ranks, %.1f h on 2 threads (at the "
          "rates above)" % (one["dt"], nsteps, nsteps * one["step"] / 3600,
                            nsteps * res["2 ranks"]["step"] / 3600,
                            nsteps * res["2 threads"]["step"] / 3600))
    for label, np_, _, _, _ in cases:
        if "|" in label:
            print("  %s: %.1f h" % (label, nsteps * res[label]["step"] / 3600))
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("build")
    ap.add_argument("--quick", action="store_true", help="smaller systems, one rep")
    ap.add_argument("--lmp", help="reference lmp (default: build it with "
                    "bench/build-reference-lammps.sh BUILD)")
    ap.add_argument("--reps", type=int, help="interleaved repetitions (default 2, quick 1)")
    ap.add_argument("--skip", default="", help="comma list of pair,paper to skip")
    ap.add_argument("--compare-plugin", action="append", default=[],
                    help="another asphtriboplugin.so to time beside (e.g. an older build)")
    ap.add_argument("--out", help="work directory (default: a new one under /tmp)")
    ap.add_argument("--isa", default="avx2,baseline",
                    help="extra pair-cost rows of asph with its vector loop for these "
                    "instruction sets (comma list of avx512, avx2, baseline; '' for none)")
    ap.add_argument("--paper-reps", type=int,
                    help="interleaved reps of the paper-size cases (default 1)")
    ap.add_argument("--paper-isa", action="store_true",
                    help="the paper-size system on 2 threads with each --isa loop too")
    ap.add_argument("--mixed", action="store_true",
                    help="also the rows of pair asph with precision mixed, for the widest "
                    "ISA and each of --isa")
    ap.add_argument("--native", action="store_true",
                    help="also time sph/idealgas in a reference LAMMPS built with -O3 "
                    "-march=native (bench/build-reference-lammps.sh BUILD native, cached) "
                    "and print the ratios to it")
    ap.add_argument("--native-lmp", help="that -march=native lmp (implies --native)")
    a = ap.parse_args()
    global PAPER_REPS
    PAPER_REPS = a.paper_reps
    build = os.path.abspath(a.build)
    plugin = os.path.join(build, "asphtriboplugin.so")
    if not os.path.exists(plugin):
        sys.exit("no %s: build the package first" % plugin)
    lmp = a.lmp or subprocess.run(["sh", os.path.join(HERE, "build-reference-lammps.sh"), build],
                                  check=True, capture_output=True, text=True).stdout.split()[-1]
    native = a.native_lmp
    if a.native and not native:
        native = subprocess.run(["sh", os.path.join(HERE, "build-reference-lammps.sh"), build,
                                 "native"], check=True, capture_output=True,
                                text=True).stdout.split()[-1]
    work = a.out or tempfile.mkdtemp(prefix="asph-bench-")
    os.makedirs(work, exist_ok=True)
    reps = a.reps or (1 if a.quick else 2)
    skip = a.skip.split(",")
    load = os.getloadavg()
    print("# ASPH-TRIBO benchmark (%s)\n\nlmp: %s\nplugin: %s\nwork dir: %s\n"
          "cores: %d, load average at start: %.2f %.2f %.2f" %
          ("quick" if a.quick else "full", lmp, plugin, work, os.cpu_count(), *load))
    if "pair" not in skip:
        isas = [i for i in a.isa.split(",") if i]
        if a.mixed:
            isas += [",mixed"] + [i + ",mixed" for i in isas]
        bench_pair(lmp, plugin, work, a.quick, reps, a.compare_plugin, isas, native)
    if "paper" not in skip:
        extra = [(i, "double") for i in a.isa.split(",") if i] if a.paper_isa else []
        if a.mixed:
            extra = [(None, "mixed")] + extra + [(i, "mixed") for i, _ in extra]
        bench_paper(lmp, plugin, work, a.quick, reps, extra)
    print("\nload average at end: %.2f %.2f %.2f" % os.getloadavg())


if __name__ == "__main__":
    main()
