#!/bin/bash
# ASPH-TRIBO soak run -- run on purpose, not part of the test command.
#
#   bench/soak.sh [FACTOR] [NP] [OUTDIR]
#
#   FACTOR  sliding length of examples/smooth in units of its default (0.4 us =
#           20 um at 50 m/s); default 100 (measured: 43 min on 1 core). The
#           isolated block runs FACTOR x 10000 steps (100: 25 min).
#   NP      MPI ranks (default 1; >1 runs under mpirun)
#   OUTDIR  work directory (default /tmp/asph-soak-$USER); logs, RSS samples and
#           restart files stay there. Run again with the same OUTDIR after an
#           interruption (a stopped machine, a killed job) and the smooth run goes on
#           from its newest restart file (examples/common/in.resume) as a new segment
#           (soak.part2.log, ...); a finished part is not run again.
#   env     LMP_ASPH (default: build/lmp_asph of this tree if it exists, else
#           lmp_asph on PATH), MPIRUN (default mpirun), SAMPLE (RSS sample
#           interval in seconds, default 2), ONLY (smooth or block: run one of them),
#           RSTEPS (restart interval of the smooth run, steps, default 5000)
#
# Two runs, each checked at the end (exit status 1 if a check fails):
#   1. examples/smooth (all its stages, periodic restart files on), FACTOR x its
#      sliding length: exit status 0, no ERROR, no fix asph fault or warning, every
#      thermo value finite, the resident memory (VmRSS of rank 0, sampled) flat:
#      growth after the first 20 % of the run below 2 MB + 2 % (in each segment of
#      a continued run), the sliding finished.
#   2. an isolated ASPH solid (periodic 6^3 block, pair asph + fix asph, random
#      velocities, no external force, nothing held): total momentum drift, relative
#      to the largest sum |m v| of the run, below 1e-15 per step (round-off of the
#      force sums; it accumulates linearly while the state is nearly static, as
#      here once the viscosity has damped the motion), and memory flat as above.
set -u
FACTOR=${1:-100}
NP=${2:-1}
OUT=${3:-/tmp/asph-soak-${USER:-user}}
SRC=$(cd "$(dirname "$0")/.." && pwd)
if [ -z "${LMP_ASPH:-}" ]; then
  if [ -x "$SRC/build/lmp_asph" ]; then LMP_ASPH=$SRC/build/lmp_asph; else LMP_ASPH=lmp_asph; fi
fi
MPIRUN=${MPIRUN:-mpirun}
SAMPLE=${SAMPLE:-2}
PY=/usr/bin/python3
[ -x $PY ] || PY=python3

RSTEPS=${RSTEPS:-5000}
mkdir -p "$OUT/smooth" "$OUT/block"
cp "$SRC"/examples/smooth/in.smooth "$SRC"/examples/smooth/smooth-small.* "$OUT/smooth/"

launch() {    # dir, log, args...: run lmp_asph in dir, sample rank 0's RSS to log.rss
  local dir=$1 log=$2; shift 2
  local pre=()
  [ "$NP" -gt 1 ] && pre=("$MPIRUN" --allow-run-as-root --oversubscribe -np "$NP")
  (cd "$dir" && exec "${pre[@]}" "$LMP_ASPH" "$@" -log "$log" > "$log.screen" 2>&1) &
  local pid=$! t0=$SECONDS lpid
  : > "$dir/$log.rss"
  while kill -0 $pid 2> /dev/null; do
    # rank 0: the lmp_asph process itself (exec), or mpirun's oldest lmp_asph child
    lpid=$pid
    [ "$NP" -gt 1 ] && lpid=$(pgrep -o -P $pid -x lmp_asph 2> /dev/null || true)
    if [ -n "$lpid" ] && [ -r /proc/$lpid/status ]; then
      echo "$((SECONDS - t0)) $(awk '/VmRSS/ {print $2}' /proc/$lpid/status)" >> "$dir/$log.rss"
    fi
    sleep "$SAMPLE"
  done
  wait $pid
  echo $? > "$dir/$log.rc"
  echo $((SECONDS - t0)) > "$dir/$log.time"
}

SLIDE=$($PY -c "print('%g' % (0.4 * $FACTOR))")
echo "soak: $LMP_ASPH, $NP rank(s), smooth sliding $SLIDE us ($FACTOR x default), in $OUT"
ONLY=${ONLY:-}
COMMON=("-var" "common" "$SRC/examples/common" "-var" "pot" "$SRC/potentials/SiO2_alpha.asph")
SM=$OUT/smooth
segments() { ls "$SM"/soak.log "$SM"/soak.part*.log 2> /dev/null | sort -V; }
finished() { [ -f "$1.rc" ] && [ "$(cat "$1.rc")" = 0 ] && grep -q "^sliding: t = " "$1"; }
if [ "$ONLY" != block ]; then
  last=$(segments | tail -1)
  if [ -z "$last" ]; then
    launch "$SM" soak.log -in in.smooth -var slide "$SLIDE" -var every 200 \
      -var rsteps "$RSTEPS" -var rname soak "${COMMON[@]}"
  elif finished "$last"; then
    echo "soak: the smooth run is finished ($(basename "$last")); not run again"
  else
    restart=$(ls "$SM"/soak.*.restart 2> /dev/null | sort -V | tail -1)
    if [ -z "$restart" ]; then
      echo "soak: $SM holds an unfinished run without a restart file; remove $OUT to start again" >&2
      exit 2
    fi
    k=$(( $(segments | wc -l) + 1 ))
    echo "soak: continuing the smooth run from $(basename "$restart") as soak.part$k.log"
    launch "$SM" "soak.part$k.log" -in "$SRC/examples/common/in.resume" -var restart "$(basename "$restart")" \
      -var slide "$SLIDE" -var every 200 -var rsteps "$RSTEPS" -var rname soak "${COMMON[@]}"
  fi
fi

NBLOCK=$($PY -c "print(int($FACTOR * 10000))")
cat > "$OUT/block/in.block" << EOF
# isolated ASPH solid (periodic, so that it cannot fly apart: a free block under
# pressure u > 0 expands, and the shrink-wrapped box and LAMMPS' neighbour bins grow
# with it): momentum must be conserved to round-off
units micro
atom_style asph
atom_modify map array
boundary p p p
comm_modify vel yes
lattice sc 1.0
region box block 0 6 0 6 0 6
create_box 1 box
create_atoms 1 box
mass 1 1.061
asph_shape all 0.8 0.7 0.9 10 20 30 rho 1.061 u 10
pair_style asph shear 100
pair_coeff 1 1 5.0
velocity all create 0.05 4928 dist gaussian mom yes rot no
neigh_modify delay 0 every 1 check yes
fix int all asph cfl 0.3
variable px equal mass(all)*vcm(all,x)
variable py equal mass(all)*vcm(all,y)
variable pz equal mass(all)*vcm(all,z)
variable am atom mass*(abs(vx)+abs(vy)+abs(vz))
compute am all reduce sum v_am
thermo_style custom step dt v_px v_py v_pz c_am f_int[3] f_int[4]
thermo_modify format float %.17g norm no
thermo 1000
run $NBLOCK
EOF
if [ "$ONLY" != smooth ]; then
  if [ -f "$OUT/block/block.log.rc" ] && [ "$(cat "$OUT/block/block.log.rc")" = 0 ]; then
    echo "soak: the block run is finished; not run again"
  else
    launch "$OUT/block" block.log -in in.block
  fi
fi

$PY - "$OUT" "$ONLY" << 'EOF'
import glob, math, os, re, sys
out, only = sys.argv[1], sys.argv[2]
ok = True

def fail(msg):
    global ok
    ok = False
    print("  FAIL:", msg)

def thermo_rows(text):
    """(header, rows) of every thermo block"""
    rows, head = [], None
    for line in text.splitlines():
        w = line.split()
        if w and w[0] == "Step":
            head = w
            continue
        if head and w and len(w) == len(head) and re.match(r"^-?\d+$", w[0]):
            rows.append((head, w))
        elif head and w and w[0] == "Loop":
            head = None
    return rows

def rss_check(path):
    s = [tuple(map(float, l.split())) for l in open(path) if len(l.split()) == 2]
    name = os.path.basename(path)
    if len(s) < 5:
        print(f"  {name}: only {len(s)} samples (too short to judge)")
        return
    k = max(1, len(s) // 5)
    base, last, peak = s[k][1], s[-1][1], max(v for _, v in s[k:])
    grow = peak - base
    print(f"  {name}: {len(s)} samples over {s[-1][0]:.0f} s; at 20 %: {base / 1024:.1f} MB, "
          f"end {last / 1024:.1f} MB, peak after 20 %: {peak / 1024:.1f} MB "
          f"(growth {grow:.0f} kB)")
    if grow > 2048 + 0.02 * base:
        fail(f"memory grows by {grow:.0f} kB in {name}")

def segment_logs(d, first):
    """the run's logs in order: first, then first's continuations (soak.part2.log, ...)"""
    parts = glob.glob(f"{d}/{first[:-4]}.part*.log")
    parts.sort(key=lambda p: int(re.search(r"part(\d+)\.log$", p).group(1)))
    return [f"{d}/{first}"] + parts

for name, first in (("smooth", "soak.log"), ("block", "block.log")):
    if only and name != only:
        continue
    d = f"{out}/{name}"
    logs = segment_logs(d, first)
    times = [int(open(f"{l}.time").read()) if os.path.exists(f"{l}.time") else None for l in logs]
    print(f"{name}: {len(logs)} segment(s), "
          + ", ".join(f"{os.path.basename(l)} {t} s" if t is not None else
                      f"{os.path.basename(l)} interrupted" for l, t in zip(logs, times)))
    rc = int(open(f"{logs[-1]}.rc").read()) if os.path.exists(f"{logs[-1]}.rc") else None
    if rc != 0:
        fail(f"exit status {rc} of {os.path.basename(logs[-1])}")
    rows = []
    for l in logs:
        text = open(l).read()
        screen = open(f"{l}.screen").read() if os.path.exists(f"{l}.screen") else ""
        for bad in ("ERROR", "WARNING: fix asph", "Segmentation", "Lost atoms"):
            if bad in text or bad in screen:
                fail(f"{bad!r} in {os.path.basename(l)}")
        rows += thermo_rows(text)
        rss_check(f"{l}.rss")
    nonfinite = sum(1 for _, w in rows for v in w if not math.isfinite(float(v)))
    steps = rows[-1][1][0] if rows else "?"
    print(f"  {len(rows)} thermo rows, last step {steps}, non-finite values: {nonfinite}")
    if nonfinite:
        fail("non-finite thermo values")
    if name == "smooth":
        m = re.findall(r"^sliding: t = (\S+) us, V t = (\S+) um", open(logs[-1]).read(), re.M)
        print("  " + (f"sliding to t = {m[-1][0]} us, V t = {m[-1][1]} um" if m
                      else "no sliding summary"))
        if not m:
            fail("the sliding stage did not finish")
        mu = [float(w[h.index("c_fric[3]")]) for h, w in rows if "c_fric[3]" in h and "f_spr[5]" in h]
        if mu:
            half = mu[len(mu) // 2:]
            print(f"  mu over the second half of sliding: mean {sum(half) / len(half):.4g}, "
                  f"min {min(half):.4g}, max {max(half):.4g}")
    else:
        p = [(int(w[0]), [float(w[h.index(c)]) for c in ("v_px", "v_py", "v_pz")],
              float(w[h.index("c_am")]), float(w[h.index("f_int[3]")]), float(w[h.index("f_int[4]")]))
             for h, w in rows if "v_px" in h]
        if p:
            p0, amax, nstep = p[0][1], max(r[2] for r in p), max(p[-1][0], 1)
            drift = max(max(abs(a - b) for a, b in zip(q, p0)) for _, q, _, _, _ in p) / amax
            e0, e1 = p[0][3], p[-1][3]
            print(f"  momentum drift over {nstep} steps: {drift:.3g} of the largest sum |m v| "
                  f"({drift / nstep:.3g} per step); energy {e0:.10g} -> {e1:.10g} "
                  f"(rel {abs(e1 - e0) / abs(e0):.3g}); faults counted: {p[-1][4]:.0f}")
            if drift > 1e-15 * nstep:
                fail(f"momentum drift {drift:.3g} above 1e-15 per step")
print("soak:", "PASS" if ok else "FAIL")
sys.exit(0 if ok else 1)
EOF
