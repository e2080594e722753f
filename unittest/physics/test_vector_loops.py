"""pair_style asph's cluster-pair loop (pair_asph_cluster.h, pair_asph_loop.h) in a
small fully periodic box whose cutoff reaches over several periodic images, against
the numpy transcription of test_pair_reference.py summed over the images: every
ordered pair (i, image of j) within the cutoff once, self-images included. Run for
each vector loop the CPU has (`isa avx512|avx2|baseline`), in both precisions
(`precision double|mixed`) and for newton on and off; a loop the CPU lacks (or an
unknown name) asked for by keyword isa is a LAMMPS error, not a fall-back.

Catches: an owned-ghost pair computed on both sides or on neither (the per-lane rule
or its per-cluster shortcut, e.g. a reversed comparison: errors of order 1), the
self pair of a cluster counted twice or not at all, a lane of a partly filled cluster
that adds something, a pair dropped by the bounding-box tests, a loop compiled for
one instruction set that differs from the others, the dispatch ignoring the
keyword isa or falling back silently, a float loop whose error exceeds float
round-off (RTOL; measured: at most 3e-7)."""

import json
import os

import numpy as np
import pytest

from asph_testutil import ISAS, isa_params, run_python
from test_pair_reference import MASSES, reference

BOX, CUT, N = 3.0, 4.2, 21    # 21 atoms: two full clusters of 8 and one of 5
# the largest relative error against the reference, per precision (doc/pair_asph.md,
# Precision: float per pair, sums in double)
RTOL = {"double": 1e-12, "mixed": 1e-6}


def system(seed=11):
    rng = np.random.default_rng(seed)
    x = rng.uniform(0, BOX, (N, 3))
    G = []
    for _ in range(N):
        Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        G.append(Q @ np.diag(rng.uniform(0.6, 1.2, 3)) @ Q.T)
    S = rng.normal(0, 3.0, (N, 6))
    S[:, :3] -= S[:, :3].mean(1, keepdims=True)
    return dict(x=x, types=[1 + k % 2 for k in range(N)], v=rng.normal(0, 2.0, (N, 3)),
                rho=rng.uniform(1, 2, N), u=rng.uniform(1, 5, N), G=np.array(G), S=S)


def reference_periodic(c):
    """Sum the free-space reference over images: atom i against every image of j."""
    m = np.array([MASSES[t] for t in c["types"]])
    n = int(np.ceil(CUT / BOX))    # |x_i - x_j| < BOX: |shift| < BOX + CUT
    f, drho, du, L = np.zeros((N, 3)), np.zeros(N), np.zeros(N), np.zeros((N, 9))
    for i in range(N):
        for sx in range(-n, n + 1):
            for sy in range(-n, n + 1):
                for sz in range(-n, n + 1):
                    shift = BOX * np.array([sx, sy, sz])
                    for j in range(N):
                        if i == j and not (sx or sy or sz):
                            continue
                        if np.linalg.norm(c["x"][i] - c["x"][j] - shift) >= CUT:
                            continue
                        k = [i, j]
                        ref = reference(np.array([c["x"][i], c["x"][j] + shift]), c["v"][k],
                                        m[k], c["rho"][k], c["u"][k], c["G"][k], c["S"][k])
                        f[i] += ref[0][0]
                        drho[i] += ref[1][0]
                        du[i] += ref[2][0]
                        L[i] += ref[3][0].reshape(9)
    return dict(f=f, drho=drho, du=du, L=L)


CHILD = """
import json, re
import numpy as np
import asphtribo
from lammps import LMP_STYLE_ATOM, LMP_TYPE_ARRAY
c = json.load(open("system.json"))
lmp = asphtribo.lammps(cmdargs=["-log", "log.child", "-screen", "none", "-nocite"])
lmp.commands_string('''units micro
atom_style asph
atom_modify map array
boundary p p p
newton {newton}
comm_modify vel yes
region box block 0 {box} 0 {box} 0 {box}
create_box 2 box
mass 1 {m1}
mass 2 {m2}
pair_style asph alpha_W 0.1 h_cr 1.4 alpha_Pi 2 beta_Pi 5 eps 0.01 shear 30 precision {prec} isa {isa}
pair_coeff * * {cut}
fix int all asph
''')
for t, p in zip(c["types"], c["x"]):
    lmp.command("create_atoms %d single %r %r %r units box" % (t, p[0], p[1], p[2]))
ids = np.array(lmp.numpy.extract_atom("id")) - 1
for name, key in [("v", "v"), ("rho", "rho"), ("esph", "u"), ("smd_stress", "S")]:
    lmp.numpy.extract_atom(name)[:] = np.array(c[key])[ids]
lmp.numpy.extract_atom("smd_data_9")[:] = np.array(c["G"])[ids].reshape(-1, 9)
lmp.command("run 0")
order = np.argsort(np.array(lmp.numpy.extract_atom("id")))
get = lambda name: np.array(lmp.numpy.extract_atom(name))[order].tolist()
L = np.array(lmp.numpy.extract_fix("int", LMP_STYLE_ATOM, LMP_TYPE_ARRAY))[order].tolist()
out = dict(f=get("f"), drho=get("drho"), du=get("desph"), L=L)
lmp.close()
out["isa"], out["prec"] = re.search(r"vector loop: (\\w+), precision (\\w+)",
                                    open("log.child").read()).groups()
json.dump(out, open("out.json", "w"))
"""


@pytest.fixture(scope="module")
def sys_ref():
    c = system()
    return c, reference_periodic(c)


def run_child(c, isa, newton, tmp_path, prec="double", ok=True):
    with open(tmp_path / "system.json", "w") as f:
        json.dump({k: np.asarray(v).tolist() for k, v in c.items()}, f)
    p = run_python(CHILD.format(isa=isa, newton=newton, box=BOX, cut=CUT, m1=MASSES[1],
                                m2=MASSES[2], prec=prec), cwd=str(tmp_path))
    if not ok:
        return p
    assert p.returncode == 0, p.out[-3000:]
    with open(tmp_path / "out.json") as f:
        return json.load(f)


@pytest.mark.parametrize("prec,newton", [("double", "on"), ("double", "off"), ("mixed", "on")])
@pytest.mark.parametrize("isa", isa_params())
def test_loop_matches_image_sum(sys_ref, isa, prec, newton, tmp_path):
    c, ref = sys_ref
    # the cutoff reaches beyond the box: self-images and several images of each pair
    assert CUT > BOX
    got = run_child(c, isa, newton, tmp_path, prec)
    assert (got["isa"], got["prec"]) == (isa, prec)
    worst = 0.0
    for name in ("f", "drho", "du", "L"):
        err = np.abs(np.array(got[name]) - ref[name]).max() / np.abs(ref[name]).max()
        print(f"{isa} {prec} newton {newton} {name}: relative error {err:.3g}")
        assert err < RTOL[prec], name
        worst = max(worst, err)
    if prec == "mixed":
        assert worst > 1e-10    # float is used


# Catches: a loop asked for that does not run (a silent fall-back to a narrower one),
# and an unknown name taken as the default. On a CPU without AVX-512 (or AVX2) those
# cases check the error; here every ISA the CPU lacks and names that exist nowhere
# (the choice among the loops alone, for CPUs without them: math.ClusterLoopPick).
MESSAGE = {"avx512": "names a vector loop that this CPU or this build cannot run",
           "avx2": "names a vector loop that this CPU or this build cannot run",
           "sse9": "must be auto, avx512, avx2 or baseline",
           "AVX2": "must be auto, avx512, avx2 or baseline"}


@pytest.mark.parametrize("isa", [i for i in MESSAGE if i not in ISAS])
def test_loop_the_cpu_cannot_run_is_an_error(sys_ref, isa, tmp_path):
    p = run_child(sys_ref[0], isa, "on", tmp_path, ok=False)
    assert p.returncode != 0 and not (tmp_path / "out.json").exists(), p.out[-2000:]
    log = (tmp_path / "log.child").read_text() + p.out    # (2021: the log; 2025: raised)
    assert f"pair_style asph: isa = '{isa}' {MESSAGE[isa]}" in log, log[-2000:]


# Catches: isa auto not taking the widest loop that runs.
def test_isa_auto_is_the_widest(sys_ref, tmp_path):
    got = run_child(sys_ref[0], "auto", "on", tmp_path)
    assert got["isa"] == ISAS[0]
