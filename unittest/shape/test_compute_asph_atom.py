"""compute asph/atom: 30 per-atom columns against the per-atom arrays read through
the Python module, p and c of the ideal-gas EOS (doc/model.md section 4), kernel
semi-axes, the ellipsoid for OVITO (radii and quaternion turned back into G), group
restriction, dump custom, compute reduce, 1 vs 2 MPI ranks, bad arguments."""

import re

import numpy as np
import pytest
from lammps import LMP_STYLE_ATOM, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, LMP_TYPE_VECTOR

from asph_testutil import block_script, expect_error, new_lammps, run_lmp

NCOLS = 30
NOLD = 23      # columns 1-23 (before the radii 24-26 and the quaternion 27-30)


def random_state(lmp, seed=3):
    """Non-diagonal G with an SPD symmetric part and a small antisymmetric part (so a
    transposed copy of G is seen), arbitrary S, rho > 0, u >= 0 with some u = 0."""
    rng = np.random.default_rng(seed)
    n = lmp.extract_global("nlocal")
    g = lmp.numpy.extract_atom("smd_data_9")
    for i in range(n):
        a, b = rng.normal(size=(3, 3)), rng.normal(size=(3, 3))
        g[i] = (0.05 * a @ a.T + 0.02 * np.eye(3) + 0.005 * (b - b.T)).ravel()
    lmp.numpy.extract_atom("smd_stress")[:] = rng.normal(size=(n, 6))
    lmp.numpy.extract_atom("rho")[:] = 2.0 + rng.random(n)
    u = rng.random(n)
    u[::4] = 0.0
    lmp.numpy.extract_atom("esph")[:] = u


def expected(lmp, h_cr, groupmask=None):
    """Columns 1-23 from the atom arrays, in the current local order."""
    G = np.array(lmp.numpy.extract_atom("smd_data_9"), copy=True)
    S = np.array(lmp.numpy.extract_atom("smd_stress"), copy=True)
    rho = np.array(lmp.numpy.extract_atom("rho"), copy=True)
    u = np.array(lmp.numpy.extract_atom("esph"), copy=True)
    p = (h_cr - 1.0) * rho * u
    with np.errstate(invalid="ignore", divide="ignore"):
        c = np.where(rho > 0, np.sqrt(np.maximum(0.0, h_cr * p / rho)), 0.0)
    axes = np.zeros((len(rho), 3))
    det = np.zeros(len(rho))
    for i in range(len(rho)):
        m = G[i].reshape(3, 3)
        lam = np.linalg.eigvalsh(0.5 * (m + m.T))
        axes[i] = -np.sort(-np.where(lam > 0, 1.0 / np.where(lam > 0, lam, 1.0), 0.0))
        det[i] = np.linalg.det(m)
    out = np.column_stack([G, S, rho, u, p, c, axes, det])
    if groupmask is not None:
        out[~groupmask] = 0.0
    return out


def peratom(lmp, cid="a"):
    return np.array(lmp.numpy.extract_compute(cid, LMP_STYLE_ATOM, LMP_TYPE_ARRAY), copy=True)


@pytest.mark.parametrize("h_cr", [None, 1.67])
def test_columns_equal_atom_arrays(h_cr):
    """Catches: a column shifted or swapped (e.g. S in G's place, column-major G),
    p without the -1, h_cr keyword ignored, c from p instead of h_cr p / rho,
    ascending or diagonal (1/G_ii) semi-axes, eigenvalues instead of 1/lambda."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=4))
    random_state(lmp)
    lmp.command("compute a all asph/atom" + (f" h_cr {h_cr}" if h_cr else ""))
    lmp.command("run 0")     # may sort atoms: read everything afterwards
    got = peratom(lmp)
    ref = expected(lmp, h_cr or 1.4)
    assert got.shape == (64, NCOLS)
    np.testing.assert_allclose(got[:, :NOLD], ref, rtol=1e-12, atol=1e-14)
    u0 = np.array(lmp.numpy.extract_atom("esph")) == 0.0
    assert u0.any() and not got[u0, 17].any() and not got[u0, 18].any()   # p = c = 0 at u = 0
    assert (got[~u0, 18] > 0).all()
    assert (np.diff(got[:, 19:22], axis=1) <= 0).all()                      # descending
    lmp.close()


def test_group_restriction_unset_G_and_zero_rho():
    """Atoms outside the group are 0; inside, an unset G (all zero) gives semi-axes
    0 and det 0 and rho = 0 gives c = 0, not NaN (catches 1/0 and 0/0)."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=4))
    lmp.commands_string("region low block INF INF INF INF INF 1.5\ngroup low region low")
    random_state(lmp)
    x = lmp.numpy.extract_atom("x")
    top = x[:, 2] > 2.5
    lmp.numpy.extract_atom("smd_data_9")[top] = 0.0
    lmp.numpy.extract_atom("rho")[top] = 0.0
    lmp.commands_string("compute a low asph/atom\ncompute b all asph/atom\nrun 0")
    low = np.array(lmp.numpy.extract_atom("x"))[:, 2] < 1.5
    np.testing.assert_allclose(peratom(lmp, "a")[:, :NOLD], expected(lmp, 1.4, low),
                               rtol=1e-12, atol=1e-14)
    assert not peratom(lmp, "a")[~low].any()        # also the quaternion: 0 0 0 0
    b = peratom(lmp, "b")
    assert np.isfinite(b).all()
    top = np.array(lmp.numpy.extract_atom("x"))[:, 2] > 2.5
    assert not b[top][:, [18, 19, 20, 21, 22, 23, 24, 25]].any()
    np.testing.assert_array_equal(b[top][:, 26:30], np.broadcast_to([0, 0, 0, 1], (top.sum(), 4)))
    lmp.close()


def test_asph_shape_semi_axes_and_det():
    """With asph_shape (0.2, 0.1, 0.05): semi-axes (20, 10, 5), det G = 1e-3."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=3) + "asph_shape all 0.2 0.1 0.05 10 25 60 rho 2.648 u 1\n"
                        "compute a all asph/atom\nrun 0")
    got = peratom(lmp)
    np.testing.assert_allclose(got[:, 19:22], np.broadcast_to([20, 10, 5], (27, 3)), rtol=1e-12)
    np.testing.assert_allclose(got[:, 22], 1e-3, rtol=1e-12)
    np.testing.assert_allclose(got[:, 17], 0.4 * 2.648, rtol=1e-14)          # p
    np.testing.assert_allclose(got[:, 18], np.sqrt(1.4 * 0.4), rtol=1e-14)   # c
    lmp.close()


# ---- the ellipsoid for OVITO: radii (24-26) and quaternion X Y Z W (27-30)

def quat_matrix(q):
    """Rotation matrix of the unit quaternion (x, y, z, w) (Shoemake's, OVITO's)."""
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def rebuild_G(row, scale=1.0):
    """G = R diag(scale / r_k) R^T from the radii r and the quaternion of one row, and R."""
    R = quat_matrix(row[26:30])
    return R @ np.diag(scale / row[23:26]) @ R.T, R


def rotation_T(phi, psi, theta):
    """Eq. 9 with the erratum of T(3,1) (doc/asph_shape.md), degrees: row k = axis k."""
    f, p, t = np.radians([phi, psi, theta])
    cf, sf, cp, sp, ct, st = np.cos(f), np.sin(f), np.cos(p), np.sin(p), np.cos(t), np.sin(t)
    return np.array([[cp * cf, cp * sf, -sp],
                     [st * sp * cf - ct * sf, st * sp * sf + ct * cf, cp * st],
                     [ct * sp * cf + st * sf, ct * sp * sf - st * cf, cp * ct]])


def check_ellipsoids(got, G, scale=1.0):
    """Every row: unit quaternion with W >= 0, a proper rotation (det +1), the radii a
    permutation of columns 20-22 times scale, and G rebuilt to round-off."""
    for row, g in zip(got, G):
        g = g.reshape(3, 3)
        assert abs(np.linalg.norm(row[26:30]) - 1.0) < 1e-14 and row[29] >= 0.0
        back, R = rebuild_G(row, scale)
        assert abs(np.linalg.det(R) - 1.0) < 1e-14
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-14)
        np.testing.assert_allclose(np.sort(row[23:26]), np.sort(scale * row[19:22]), rtol=1e-14)
        np.testing.assert_allclose(back, 0.5 * (g + g.T), rtol=0, atol=1e-13 * abs(g).max())


@pytest.mark.parametrize("scale", [None, 0.05])
def test_radii_and_quaternion_rebuild_sheared_G(scale):
    """Random symmetric positive definite G (sheared: no zero off-diagonal): R diag(s/r) R^T
    from the radii and the quaternion is G to round-off. Catches radii not in the
    quaternion's axis order, a transposed rotation, (w, x, y, z) order, a left-handed
    frame, the scale not applied."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=4))
    rng = np.random.default_rng(7)
    g = lmp.numpy.extract_atom("smd_data_9")
    for i in range(lmp.extract_global("nlocal")):
        a = rng.normal(size=(3, 3))
        g[i] = (0.05 * a @ a.T + 0.02 * np.eye(3)).ravel()
    lmp.command("compute a all asph/atom" + (f" scale {scale}" if scale else ""))
    lmp.command("run 0")
    G = np.array(lmp.numpy.extract_atom("smd_data_9"), copy=True)
    got = peratom(lmp)
    assert (abs(G[:, [1, 2, 5]]) > 1e-5).all()            # every G12, G13, G23 non-zero
    check_ellipsoids(got, G, scale or 1.0)
    lmp.close()


SHAPES = [  # G11 G22 G33 phi psi theta
    (0.2, 0.1, 0.05, 10, 25, 20), (0.2, 0.1, 0.05, 45, 45, 45), (0.3, 0.2, 0.1, 120, -70, 200),
    (0.2, 0.2, 0.05, 10, 25, 60), (0.2, 0.05, 0.05, -30, 60, 15), (0.2, 0.2, 0.2, 10, 25, 60)]


@pytest.mark.parametrize("shape", SHAPES, ids=[" ".join(map(str, s)) for s in SHAPES])
def test_rotated_asph_shape_rebuilds(shape):
    """asph_shape with angles, also with two or three equal G_ii: G rebuilt to
    round-off; the radius of a distinct G_ii points along that row of T."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=2) + "asph_shape all {} {} {} {} {} {}\n".format(*shape)
                        + "compute a all asph/atom\nrun 0")
    got = peratom(lmp)
    check_ellipsoids(got, np.array(lmp.numpy.extract_atom("smd_data_9")))
    T = rotation_T(*shape[3:])
    for k in range(3):
        if sum(abs(shape[k] - shape[j]) < 1e-12 for j in range(3)) == 1:
            R = quat_matrix(got[0, 26:30])
            col = int(np.argmin(abs(got[0, 23:26] - 1 / shape[k])))
            assert abs(got[0, 23 + col] - 1 / shape[k]) < 1e-12
            assert abs(abs(R[:, col] @ T[k]) - 1.0) < 1e-13
    lmp.close()


def test_quaternion_known_values():
    """Small angles: the frame is T^T itself (each lab axis keeps its own principal
    axis), radii (1/G11, 1/G22, 1/G33) in that order; zero angles: identity, exactly,
    also with equal G_ii; all equal: identity at any angles."""
    lmp = new_lammps()
    cases = [((0.2, 0.1, 0.05, 10, 25, 20), None), ((0.2, 0.1, 0.05, 0, 0, 0), [0, 0, 0, 1]),
             ((0.2, 0.2, 0.1, 0, 0, 0), [0, 0, 0, 1]), ((0.2, 0.2, 0.2, 10, 25, 60), [0, 0, 0, 1])]
    lmp.commands_string(block_script(n=2) + "compute a all asph/atom")
    for shape, q in cases:
        lmp.commands_string("asph_shape all {} {} {} {} {} {}\nrun 0".format(*shape))
        got = peratom(lmp)
        np.testing.assert_allclose(got[:, 23:26], np.broadcast_to(1 / np.array(shape[:3]), (8, 3)),
                                   rtol=1e-13)
        if q is None:
            np.testing.assert_allclose(quat_matrix(got[0, 26:30]), rotation_T(*shape[3:]).T,
                                       atol=1e-14)
        else:
            np.testing.assert_allclose(got[:, 26:30], np.broadcast_to(q, (8, 4)), atol=1e-15)
    lmp.close()


def test_equal_eigenvalues_do_not_depend_on_the_solver():
    """G of (0.2, 0.2, 0.05) turned about its symmetry axis z by phi is the same G up to
    round-off, whose two equal eigenvalues leave the eigenvectors in the xy plane to
    the solver: the quaternion must not follow that choice (it is identity)."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=2) + "compute a all asph/atom")
    quats = []
    for phi in (0, 17, 30, 45, 60, 89):
        lmp.commands_string(f"asph_shape all 0.2 0.2 0.05 {phi} 0 0\nrun 0")
        quats.append(peratom(lmp)[0, 26:30])
    np.testing.assert_allclose(quats, np.broadcast_to([0, 0, 0, 1], (6, 4)), atol=1e-12)
    lmp.close()


def test_reduce_ave_and_dump_custom(tmp_path):
    """compute reduce ave c_a[1..9] is the numpy mean of G_ij (paper Fig. 4b);
    dump custom c_a[k] writes the same numbers as the compute."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=4))
    random_state(lmp, seed=11)
    dump = tmp_path / "dump.asph"
    cols = " ".join(f"c_a[{k}]" for k in range(1, NCOLS + 1))
    lmp.commands_string(f"""compute a all asph/atom
compute r all reduce ave {" ".join(f"c_a[{k}]" for k in range(1, 10))}
dump d all custom 1 {dump} id {cols}
dump_modify d format float %.17g
run 0""")
    mean = np.array(lmp.numpy.extract_compute("r", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR), copy=True)
    G = np.array(lmp.numpy.extract_atom("smd_data_9"))
    np.testing.assert_allclose(mean, G.mean(axis=0), rtol=1e-13, atol=1e-16)
    ids = np.array(lmp.numpy.extract_atom("id"))
    got = peratom(lmp)[np.argsort(ids)]
    lmp.close()
    lines = dump.read_text().splitlines()
    start = lines.index(next(l for l in lines if l.startswith("ITEM: ATOMS"))) + 1
    table = np.array([[float(v) for v in l.split()] for l in lines[start:]])
    table = table[np.argsort(table[:, 0])]
    np.testing.assert_array_equal(table[:, 1:], got)


# "low" is cut by the 2-rank domain split (along z or y), so each rank holds part of it
MPI_SCRIPT = block_script(n=6, extra="""region low block INF 2.5 INF INF INF INF
group low region low
group high subtract all low
asph_shape low 0.2 0.2 0.05 10 25 60 rho 2.648 u 0.3
asph_shape high 0.3 0.2 0.1 45 45 45 rho 2.0 x0 yes
compute a all asph/atom
compute r all reduce ave c_a[*]
compute s low reduce sum c_a[1] c_a[23]
thermo_style custom step c_r[*] c_s[*]
thermo_modify format float %.17g
run 0
""")


def thermo_values(out):
    lines = out.splitlines()
    i = next(k for k, l in enumerate(lines) if l.split()[:2] == ["Step", "c_r[1]"])
    return np.array([float(v) for v in lines[i + 1].split()[1:]])


def test_one_and_two_ranks_agree():
    """Reductions of all 30 columns on 1 and 2 MPI ranks: catches per-rank state
    (asph_shape setting only rank 0's atoms, or logging rank 0's local count)."""
    one = run_lmp(MPI_SCRIPT, np=1)
    two = run_lmp(MPI_SCRIPT, np=2)
    assert one.returncode == 0 and two.returncode == 0, two.out[-2000:]
    assert re.search(r"1 by 1 by 2 MPI processor grid|1 by 2 by 1 MPI", two.out)
    assert two.out.count("G set on 108 atom(s) of group low") == 1   # global count, rank 0 only
    a, b = thermo_values(one.out), thermo_values(two.out)
    assert len(a) == NCOLS + 2
    np.testing.assert_allclose(a, b, rtol=1e-14, atol=1e-16)
    # and against the expected values: half the atoms with each shape
    assert abs(a[19] - 0.5 * (1 / 0.05 + 1 / 0.1)) < 1e-12            # mean largest semi-axis
    assert abs(a[NCOLS + 1] - 108 * 0.2 * 0.2 * 0.05) < 1e-12         # sum det G over low
    assert abs(a[15] - 0.5 * (2.648 + 2.0)) < 1e-12                   # mean rho


def test_h_cr_keyword_without_pair_asph_even_with_another_pair():
    """pair_style zero is no pair asph: the keyword's h_cr is used, no crash."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=2) + "pair_style zero 1.0\npair_coeff * *\n"
                        "asph_shape all 0.2 0.2 0.05 0 0 0 rho 2 u 1\n"
                        "compute a all asph/atom h_cr 1.5\nrun 0")
    np.testing.assert_allclose(peratom(lmp)[:, 17], 0.5 * 2 * 1, rtol=1e-15)
    lmp.close()


PAIRS = {
    "asph": "pair_style asph h_cr 1.67 shear 4.691e7\npair_coeff * * 4.0",
    "hybrid": "pair_style hybrid/overlay asph h_cr 1.67 shear 4.691e7 zero 4.0\n"
              "pair_coeff * * asph 4.0\npair_coeff * * zero",
}


@pytest.mark.parametrize("pair", PAIRS)
def test_h_cr_comes_from_pair_asph(pair):
    """p and c use pair asph's h_cr (also as a hybrid sub-style), which overrides the
    compute's keyword with a warning: catches p, c inconsistent with the pair's EOS."""
    p = run_lmp(block_script(n=3, extra=f"""comm_modify vel yes
asph_shape all 1 1 1 0 0 0 rho 2.648 u 1
{PAIRS[pair]}
compute a all asph/atom
compute b all asph/atom h_cr 1.5
compute ra all reduce ave c_a[18] c_a[19]
compute rb all reduce ave c_b[18] c_b[19]
thermo_style custom step c_ra[*] c_rb[*]
thermo_modify format float %.17g
run 0
"""))
    assert p.returncode == 0, p.out[-2000:]
    lines = p.out.splitlines()
    i = next(k for k, l in enumerate(lines) if l.split()[:2] == ["Step", "c_ra[1]"])
    got = np.array([float(v) for v in lines[i + 1].split()[1:]])
    pres = 0.67 * 2.648
    np.testing.assert_allclose(got, [pres, np.sqrt(1.67 * pres / 2.648)] * 2, rtol=1e-14)
    assert "WARNING: compute asph/atom: using pair asph's h_cr = 1.67, not the keyword's 1.5" \
        in p.out


# LAMMPS' own message (utils::numeric) for a value that is not a number
NOT_A_NUMBER = "Expected floating point parameter instead of '{}' in input script or data file"
ERRORS = [
    ("compute a all asph/atom foo 1", "compute asph/atom: unknown keyword 'foo'"),
    ("compute a all asph/atom h_cr", "compute asph/atom: keyword 'h_cr' needs a value"),
    ("compute a all asph/atom h_cr abc", NOT_A_NUMBER.format("abc")),
    ("compute a all asph/atom h_cr 0.5", "compute asph/atom: h_cr = 0.5 must be finite and >= 1"),
    ("compute a all asph/atom h_cr inf", NOT_A_NUMBER.format("inf")),
    ("compute a all asph/atom scale", "compute asph/atom: keyword 'scale' needs a value"),
    ("compute a all asph/atom scale x", NOT_A_NUMBER.format("x")),
    ("compute a all asph/atom scale 0", "compute asph/atom: scale = 0 must be finite and > 0"),
    ("compute a all asph/atom scale -1", "compute asph/atom: scale = -1 must be finite and > 0"),
    ("compute a nogroup asph/atom", "Could not find compute group ID"),
]


@pytest.mark.parametrize("cmd,msg", ERRORS, ids=[m for _, m in ERRORS])
def test_bad_argument_is_an_error(cmd, msg):
    expect_error(block_script(n=2, extra=cmd), re.escape(msg))


def test_error_count_and_atom_style():
    assert len(ERRORS) == 10 and len({m for _, m in ERRORS}) == len(ERRORS)
    atomic = block_script(n=2, extra="compute a all asph/atom")
    expect_error(atomic.replace("atom_style asph", "atom_style atomic"),
                 re.escape("compute asph/atom: requires atom_style asph, not 'atomic'"))
