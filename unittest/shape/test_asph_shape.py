"""asph_shape: G = T^T diag(G11, G22, G33) T (paper eq. 7-9, doc/model.md section 7 erratum),
the rho/u/x0 keywords, the group restriction, the log and every bad argument.

The reference T is written here from doc/model.md section 7, independently of asph_math.h."""

import re

import numpy as np
import pytest

from asph_testutil import block_script, expect_error, new_lammps, run_lmp


# ---------------------------------------------------------------- reference (numpy)

def T_eq9(phi, psi, theta, printed=False):
    """Eq. 9, angles in degrees. printed=False: element (3,1) corrected to
    cos(theta) sin(psi) cos(phi) + sin(theta) sin(phi) (doc/model.md section 7); printed=True:
    the paper's sin(theta) sin(psi) cos(phi) + sin(theta) sin(phi)."""
    f, p, t = np.radians([phi, psi, theta])
    cf, sf, cp, sp, ct, st = np.cos(f), np.sin(f), np.cos(p), np.sin(p), np.cos(t), np.sin(t)
    t31 = (st if printed else ct) * sp * cf + st * sf
    return np.array([[cp * cf, cp * sf, -sp],
                     [st * sp * cf - ct * sf, st * sp * sf + ct * cf, cp * st],
                     [t31, ct * sp * sf - st * cf, cp * ct]])


def G_ref(g, angles, printed=False):
    T = T_eq9(*angles, printed=printed)
    return T.T @ np.diag(g) @ T      # eq. 8


def fields(lmp):
    """G (n,3,3), rho, u, x0, x of the local atoms, sorted by atom ID."""
    order = np.argsort(lmp.numpy.extract_atom("id"))
    get = lambda name: np.array(lmp.numpy.extract_atom(name), copy=True)[order]
    return {"G": get("smd_data_9").reshape(-1, 3, 3), "rho": get("rho"), "u": get("esph"),
            "x0": get("x0"), "x": get("x")}


ANGLES = [(10, 25, 60), (0, 0, 30), (45, 45, 45), (0, 0, -60), (-45, -45, -45),
          (90, 0, 0), (0, 90, 0), (33.3, -71.2, 154.9)]
SHAPES = [(0.2, 0.2, 0.05), (0.3, 0.2, 0.1)]


def test_reference_T_is_the_rotation_of_model_md():
    """Guards the test's own reference: corrected T is orthogonal and equals
    Rx(theta) Ry(psi) Rz(phi) (passive); the printed T is not orthogonal."""
    def Rz(a):
        c, s = np.cos(np.radians(a)), np.sin(np.radians(a))
        return np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])

    def Ry(a):
        c, s = np.cos(np.radians(a)), np.sin(np.radians(a))
        return np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]])

    def Rx(a):
        c, s = np.cos(np.radians(a)), np.sin(np.radians(a))
        return np.array([[1, 0, 0], [0, c, s], [0, -s, c]])

    for phi, psi, theta in ANGLES:
        T = T_eq9(phi, psi, theta)
        np.testing.assert_allclose(T @ T.T, np.eye(3), atol=1e-15)
        np.testing.assert_allclose(T, Rx(theta) @ Ry(psi) @ Rz(phi), atol=1e-15)
    bad = T_eq9(10, 25, 60, printed=True)
    assert np.abs(bad @ bad.T - np.eye(3)).max() > 0.1     # doc/model.md section 7: 0.14


@pytest.mark.parametrize("g", SHAPES)
@pytest.mark.parametrize("angles", ANGLES)
def test_G_matches_eq8_with_corrected_T(g, angles):
    """Catches: T instead of T^T (T diag T^T), radians instead of degrees, a permuted
    tuple (theta, psi, phi), the printed (3,1) element, a G that is not exactly
    symmetric, atoms left unset."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=3))
    lmp.command("asph_shape all {} {} {} {} {} {}".format(*g, *angles))
    G = fields(lmp)["G"]
    assert len(G) == 27
    ref = G_ref(g, angles)
    for Gi in G:
        np.testing.assert_array_equal(Gi, Gi.T)                       # symmetric, exactly
        np.testing.assert_allclose(np.linalg.eigvalsh(Gi), np.sort(g), rtol=0, atol=1e-12)
        np.testing.assert_allclose(Gi, ref, rtol=0, atol=1e-14)       # row-major G_ab
    lmp.close()


def test_erratum_is_pinned():
    """At (10,25,60) the printed eq. 9 gives a different G (and wrong eigenvalues),
    so the test above fails for the printed element; at (45,45,45) the typo hides
    (sin = cos), which is why (45,45,45) alone would not catch it."""
    g = (0.2, 0.2, 0.05)
    lmp = new_lammps()
    lmp.commands_string(block_script(n=2))
    lmp.command("asph_shape all 0.2 0.2 0.05 10 25 60")
    G = fields(lmp)["G"][0]
    printed = G_ref(g, (10, 25, 60), printed=True)
    assert np.abs(G - printed).max() > 1e-3
    assert np.abs(np.linalg.eigvalsh(printed) - np.sort(g)).max() > 1e-3
    np.testing.assert_allclose(G, G_ref(g, (10, 25, 60)), atol=1e-14)
    np.testing.assert_allclose(G_ref(g, (45, 45, 45), printed=True), G_ref(g, (45, 45, 45)),
                               atol=1e-15)
    lmp.close()


def test_angles_any_finite_number_periodic():
    """(370, -335, 420) deg is (10, 25, 60) deg: catches a range check on angles."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=2))
    lmp.command("asph_shape all 0.2 0.3 0.05 370 -335 420")
    np.testing.assert_allclose(fields(lmp)["G"][0], G_ref((0.2, 0.3, 0.05), (10, 25, 60)),
                               atol=1e-14)
    lmp.close()


def test_group_restriction_and_keywords():
    """Two groups, two shapes: catches a loop that ignores the group mask, and
    rho/u/x0 set on atoms outside the group or without the keyword."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=4))
    lmp.commands_string("region low block INF INF INF INF INF 1.5\n"
                        "group low region low\ngroup high subtract all low")
    ref0 = fields(lmp)
    low = ref0["x"][:, 2] < 1.5
    assert 0 < low.sum() < len(low)

    lmp.command("asph_shape low 0.2 0.2 0.05 10 25 60 rho 2.648 u 0.25")
    d = fields(lmp)
    np.testing.assert_allclose(d["G"][low], np.broadcast_to(G_ref((0.2, 0.2, 0.05), (10, 25, 60)),
                               d["G"][low].shape), atol=1e-14)
    assert not d["G"][~low].any()                       # outside: unchanged (unset)
    assert (d["rho"][low] == 2.648).all() and not d["rho"][~low].any()
    assert (d["u"][low] == 0.25).all() and not d["u"][~low].any()
    np.testing.assert_array_equal(d["x0"], ref0["x0"])  # no x0 keyword: x0 kept

    # second group; no rho/u keyword: the values already there stay
    ids = lmp.numpy.extract_atom("id")
    lmp.numpy.extract_atom("rho")[:] = 1.0 + ids          # rho = 1 + atom ID
    lmp.command("asph_shape high 0.3 0.2 0.1 0 0 30 u 1.5 x0 no")
    d2 = fields(lmp)
    np.testing.assert_allclose(d2["G"][~low], np.broadcast_to(G_ref((0.3, 0.2, 0.1), (0, 0, 30)),
                               d2["G"][~low].shape), atol=1e-14)
    np.testing.assert_array_equal(d2["G"][low], d["G"][low])
    np.testing.assert_array_equal(d2["rho"], 1.0 + np.sort(ids))
    assert (d2["u"][~low] == 1.5).all() and (d2["u"][low] == 0.25).all()
    np.testing.assert_array_equal(d2["x0"], ref0["x0"])
    lmp.close()


def test_rho_kept_without_keyword():
    """Values the data file (here: numpy) left are not overwritten without rho/u."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=3))
    n = lmp.extract_global("nlocal")
    lmp.numpy.extract_atom("rho")[:] = 1.0 + np.arange(n)
    lmp.numpy.extract_atom("esph")[:] = 0.5 * np.arange(n)
    lmp.command("asph_shape all 0.2 0.2 0.05 0 0 0")
    np.testing.assert_array_equal(lmp.numpy.extract_atom("rho"), 1.0 + np.arange(n))
    np.testing.assert_array_equal(lmp.numpy.extract_atom("esph"), 0.5 * np.arange(n))
    lmp.close()


def test_x0_yes_is_the_unwrapped_position():
    """After a shift that wraps atoms across the periodic box, x0 yes gives
    x + image * L (catches x0 = wrapped x, and x0 reset without "x0 yes")."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=4))
    start = fields(lmp)["x"]
    lmp.command("displace_atoms all move 2.5 0.5 0 units box")
    d = fields(lmp)
    assert (d["x"][:, 0] < start[:, 0]).any()                  # some atoms wrapped
    np.testing.assert_array_equal(d["x0"], start)              # not touched by displace
    lmp.command("asph_shape all 0.2 0.2 0.05 0 0 0")
    lmp.command("asph_shape all 0.2 0.2 0.05 0 0 0 x0 no")
    np.testing.assert_array_equal(fields(lmp)["x0"], start)    # x0 kept without "x0 yes"
    lmp.command("asph_shape all 0.2 0.2 0.05 0 0 0 x0 yes")
    np.testing.assert_allclose(fields(lmp)["x0"], start + [2.5, 0.5, 0], atol=1e-12)
    lmp.close()


# ---------------------------------------------------------------- log, warnings

def test_log_reports_count_G_and_semi_axis():
    """The rank-0 log gives the atom count, G and 1/lambda_min(G) = 1/min(G11,G22,G33)."""
    p = run_lmp(block_script(n=3, extra="asph_shape all 0.2 0.1 0.05 10 25 60 rho 2.648"))
    assert p.returncode == 0, p.out[-2000:]
    assert "asph_shape: G set on 27 atom(s) of group all" in p.out
    m = re.search(r"G = \[([^\]]*)\]", p.out)
    logged = np.array([float(v) for v in m.group(1).replace(";", " ").split()]).reshape(3, 3)
    np.testing.assert_allclose(logged, G_ref((0.2, 0.1, 0.05), (10, 25, 60)), rtol=1e-9,
                               atol=1e-11)
    m = re.search(r"largest kernel semi-axis 1/lambda_min\(G\) = (\S+)", p.out)
    assert abs(float(m.group(1)) - 20.0) < 1e-8
    assert "rho = 2.648" in p.out


def test_empty_group_is_a_warning():
    """Documented choice: an empty group warns and changes nothing."""
    p = run_lmp(block_script(n=2, extra="region none block 10 11 10 11 10 11\n"
                             "group none region none\nasph_shape none 0.2 0.2 0.05 0 0 0\n"
                             "print DONE"))
    assert p.returncode == 0, p.out[-2000:]
    assert re.search(r"WARNING: asph_shape: group 'none' has no atoms", p.out)
    assert "DONE" in p.out


def test_rho_unset_warns():
    """create_atoms leaves rho = 0: asph_shape without rho says so."""
    p = run_lmp(block_script(n=2, extra="asph_shape all 0.2 0.2 0.05 0 0 0"))
    assert p.returncode == 0
    assert re.search(r"WARNING: asph_shape: 8 atom\(s\) of group 'all' have rho <= 0", p.out)
    p = run_lmp(block_script(n=2, extra="asph_shape all 0.2 0.2 0.05 0 0 0 rho 1"))
    assert "have rho <= 0" not in p.out


# ---------------------------------------------------------------- errors

OK = "asph_shape all 0.2 0.2 0.05 10 25 60"
# LAMMPS' own messages (utils::numeric, utils::logical) for a value that is not a number
# or not yes/no
NOT_A_NUMBER = "Expected floating point parameter instead of '{}' in input script or data file"
NOT_BOOLEAN = "Expected boolean parameter instead of '{}' in input script or data file"
ERRORS = [
    # (command after the block, expected ERROR text)
    ("asph_shape all 0.2 0.2 0.05 10 25", "asph_shape: expected group-ID G11 G22 G33"),
    ("asph_shape nogroup 0.2 0.2 0.05 10 25 60", "asph_shape: group ID 'nogroup' does not exist"),
    ("asph_shape all 0 0.2 0.05 10 25 60", "asph_shape: G11 = 0 must be > 0"),
    ("asph_shape all 0.2 -0.1 0.05 10 25 60", "asph_shape: G22 = -0.1 must be > 0"),
    ("asph_shape all 0.2 0.2 -1e-3 10 25 60", "asph_shape: G33 = -1e-3 must be > 0"),
    ("asph_shape all abc 0.2 0.05 10 25 60", NOT_A_NUMBER.format("abc")),
    ("asph_shape all 0.2 0.2 0.05x 10 25 60", NOT_A_NUMBER.format("0.05x")),
    ("asph_shape all 0.2 0.2 inf 10 25 60", NOT_A_NUMBER.format("inf")),
    ("asph_shape all 0.2 0.2 0.05 1x 25 60", NOT_A_NUMBER.format("1x")),
    ("asph_shape all 0.2 0.2 0.05 10 nan 60", NOT_A_NUMBER.format("nan")),
    ("asph_shape all 0.2 0.2 0.05 10 25 deg", NOT_A_NUMBER.format("deg")),
    (OK + " rho 0", "asph_shape: rho = 0 must be > 0"),
    (OK + " rho -2", "asph_shape: rho = -2 must be > 0"),
    (OK + " rho", "asph_shape: keyword 'rho' needs a value"),
    (OK + " rho two", NOT_A_NUMBER.format("two")),
    (OK + " u -0.5", "asph_shape: u = -0.5 must be >= 0"),
    (OK + " u 1 u", "asph_shape: keyword 'u' needs a value"),
    (OK + " u none", NOT_A_NUMBER.format("none")),
    (OK + " x0 maybe", NOT_BOOLEAN.format("maybe")),
    (OK + " x0", "asph_shape: keyword 'x0' needs a value"),
    (OK + " temp 300", "asph_shape: unknown keyword 'temp'"),
]


@pytest.mark.parametrize("cmd,msg", ERRORS, ids=[m for _, m in ERRORS])
def test_bad_argument_is_an_error(cmd, msg):
    """Each bad argument: a LAMMPS ERROR naming asph_shape and the offending value."""
    expect_error(block_script(n=2, extra=cmd), re.escape(msg))


def test_error_count():
    assert len(ERRORS) == 21 and len({m for _, m in ERRORS}) == len(ERRORS)


def test_requires_box_and_atom_style_asph():
    expect_error("units micro\natom_style asph\n" + OK,
                 re.escape("asph_shape: the simulation box must exist first"))
    atomic = block_script(n=2, extra=OK).replace("atom_style asph", "atom_style atomic")
    expect_error(atomic, re.escape("asph_shape: requires atom_style asph, not 'atomic'"))
