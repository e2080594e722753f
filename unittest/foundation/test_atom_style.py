"""atom_style asph: fields, defaults, data and restart round trips, bad input."""

import os

import numpy as np
import pytest

from asph_testutil import block_script, by_version, expect_error, new_lammps, run_lmp

FIELDS = {"rho": 1, "esph": 1, "smd_data_9": 9, "smd_stress": 6, "x0": 3, "v": 3, "x": 3}


def per_tag(lmp):
    """All per-atom fields of the local atoms, sorted by atom ID."""
    n = lmp.extract_global("nlocal")
    tag = lmp.numpy.extract_atom("id").copy()
    order = np.argsort(tag)
    out = {"id": tag[order]}
    for name in FIELDS:
        out[name] = np.array(lmp.numpy.extract_atom(name), copy=True)[order]
        assert len(out[name]) == n
    return out


def fill_random(lmp, seed=7):
    """Arbitrary but valid values in every field (G symmetric positive definite)."""
    rng = np.random.default_rng(seed)
    n = lmp.extract_global("nlocal")
    lmp.numpy.extract_atom("rho")[:] = 2.0 + rng.random(n)
    lmp.numpy.extract_atom("esph")[:] = rng.random(n)
    g = lmp.numpy.extract_atom("smd_data_9")
    for i in range(n):
        a = rng.normal(size=(3, 3))
        g[i] = (a @ a.T + 0.5 * np.eye(3)).ravel()
    lmp.numpy.extract_atom("smd_stress")[:] = rng.normal(size=(n, 6))
    lmp.numpy.extract_atom("x0")[:] += rng.normal(size=(n, 3))
    lmp.numpy.extract_atom("v")[:] = rng.normal(size=(n, 3))


def test_create_atoms_defaults():
    lmp = new_lammps()
    lmp.commands_string(block_script(n=3))
    d = per_tag(lmp)
    np.testing.assert_array_equal(d["x0"], d["x"])      # x0 = where it was created
    assert not d["smd_data_9"].any() and not d["smd_stress"].any()   # G unset, S = 0
    assert not d["rho"].any() and not d["esph"].any()
    lmp.close()


def round_trip(write, read, seed):
    """Fill a block with random valid state, write it, `clear`, read it back;
    returns (before, after) sorted by atom ID."""
    lmp = new_lammps()
    lmp.commands_string(block_script(n=3))
    fill_random(lmp, seed=seed)
    before = per_tag(lmp)
    lmp.command(write)
    lmp.command("clear")
    lmp.commands_string("units micro\natom_style asph\natom_modify map array\n" + read)
    after = per_tag(lmp)
    lmp.close()
    return before, after


def test_data_file_round_trip_is_exact(tmp_path):
    # data files carry id type rho u x x0 and v exactly; G and S do not fit
    # LAMMPS' 255-character data lines: without the carrier fixes (below) they
    # come back unset / zero
    data = str(tmp_path / "asph.data")
    before, after = round_trip(f"write_data {data}", f"read_data {data}", seed=7)
    for name in ["id", "rho", "esph", "x", "x0", "v"]:
        np.testing.assert_array_equal(after[name], before[name], err_msg=name)
    assert not after["smd_data_9"].any() and not after["smd_stress"].any()
    # the Atoms section has the documented columns (+ 3 image flags)
    lines = open(data).read().split("Atoms # asph")[1].strip().splitlines()
    assert len(lines[0].split()) == 13 and max(len(l) for l in lines) < 255


# G and S through data files: two fix property/atom (doc/atom_style_asph.md)
CARRIER = ("fix asphG all property/atom " +
           " ".join(f"d_asph_G{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)) + "\n" +
           "fix asphS all property/atom " +
           " ".join("d_asph_S" + c for c in ("xx", "yy", "zz", "xy", "xz", "yz")) + "\n")
READ_CARRIER = "fix asphG NULL asphG fix asphS NULL asphS"
LAMMPS_VERSION = int(os.environ.get("ASPHTRIBO_LAMMPS_VERSION", "20210929"))


def carrier_round_trip(tmp_path, seed, after_read=""):
    data = str(tmp_path / "gs.data")
    lmp = new_lammps()
    lmp.commands_string(block_script(n=3, extra=CARRIER))
    fill_random(lmp, seed=seed)
    before = per_tag(lmp)
    lmp.command(f"write_data {data}")
    lmp.command("clear")
    lmp.commands_string("units micro\natom_style asph\natom_modify map array\n" + CARRIER +
                        f"read_data {data} {READ_CARRIER}\n" + after_read + "run 0 post no\n")
    after = per_tag(lmp)
    lmp.close()
    return before, after, open(data).read()


# 29 Sep 2021 cannot: its fix property/atom writes "%g" (6 digits), and its read_data
# skips the header of a fix section that follows another fix section
NO_CARRIER = pytest.mark.skipif(LAMMPS_VERSION < 20220623, reason="LAMMPS 29 Sep 2021: "
                                "data files cannot carry G and S (doc/atom_style_asph.md)")


@NO_CARRIER
def test_data_file_carries_G_and_S_with_the_carrier_fixes(tmp_path):
    before, after, text = carrier_round_trip(tmp_path, seed=5)
    assert before["smd_data_9"].any() and before["smd_stress"].any()
    # every field exactly: fix property/atom writes the shortest exact form ({fmt}
    # "{}"), and so does the atom style for rho and u
    for name in ["id"] + list(FIELDS):
        np.testing.assert_array_equal(after[name], before[name], err_msg=name)
    # each section's line fits LAMMPS' 255 characters
    for sec in ("asphG", "asphS"):
        body = text.split("\n" + sec)[1].split("\n\n")[1]
        assert max(len(l) for l in body.splitlines()) < 255, sec


@NO_CARRIER
def test_data_file_G_is_overridden_by_asph_shape(tmp_path):
    # an atom whose G was set after read_data keeps it: the carrier only fills unset G
    before, after, _ = carrier_round_trip(tmp_path, seed=6,
                                          after_read="asph_shape all 0.2 0.2 0.1 0 0 0\n")
    g = after["smd_data_9"]
    assert g.any() and (g == g[0]).all()          # one shape for all: asph_shape's
    assert not np.isin(g, before["smd_data_9"]).all(axis=1).any()
    assert not after["smd_stress"].any()          # S stays as read_data left it (0)


def test_data_file_carrier_errors(tmp_path):
    part = "fix asphG all property/atom d_asph_G11 d_asph_G12\n"
    expect_error(block_script(n=2, extra=part) + "run 0\n",
                 r"atom_style asph: 2 of the 15 custom vectors .* define all 15")
    wrong = "fix asphG all property/atom i_asph_G11\n"
    expect_error(block_script(n=2, extra=wrong) + "run 0\n",
                 r"custom per-atom property asph_G11 must be a double vector")


def test_restart_round_trip_is_exact(tmp_path):
    rst = str(tmp_path / "asph.restart")
    before, after = round_trip(f"write_restart {rst}", f"read_restart {rst}", seed=11)
    for name in ["id"] + list(FIELDS):
        np.testing.assert_array_equal(after[name], before[name], err_msg=name)


def test_property_atom_names(tmp_path):
    data = tmp_path / "d.data"
    data.write_text(data_file(GOOD).replace("1 atoms", "2 atoms") + GOOD.replace("1 1 2.648 0.0", "2 1 3.0 0.5") + "\n")
    p = run_lmp(f"units micro\natom_style asph\nread_data {data}\n"
                "compute p all property/atom rho u\ncompute s all reduce sum c_p[1] c_p[2]\n"
                "thermo_style custom c_s[1] c_s[2]\nrun 0\n"
                'print "sums $(c_s[1]:%.6f) $(c_s[2]:%.6f)"\n')
    assert "sums 5.648000 0.500000" in p.out, p.out[-2000:]


def test_bad_atom_style_argument():
    expect_error("units micro\natom_style asph 3\n", r"atom_style asph.*no arguments, got '3'")
    expect_error("units micro\natom_style asph bogus\n", r"atom_style asph.*got 'bogus'")


GOOD = "1 1 2.648 0.0 0.5 0.5 0.5 0.5 0.5 0.5"


def data_file(line):
    return f"""LAMMPS data file for a test

1 atoms
1 atom types

0 2 xlo xhi
0 2 ylo yhi
0 2 zlo zhi

Masses

1 1.061

Atoms # asph

{line}
"""


def read_data_script(line, tmpdir):
    path = os.path.join(tmpdir, "bad.data")
    with open(path, "w") as f:
        f.write(data_file(line))
    return f"units micro\natom_style asph\nread_data {path}\nrun 0\n"


def test_good_data_line_reads(tmp_path):
    p = run_lmp(read_data_script(GOOD, str(tmp_path)) + 'print "n=$(atoms)"\n')
    assert p.returncode == 0 and "n=1" in p.out, p.out[-2000:]


@pytest.mark.parametrize("line,pattern", [
    (GOOD.rsplit(" ", 1)[0], r"Incorrect (atom )?format in (Atoms section of )?data file"),            # 9 columns
    (GOOD + " 7", r"Incorrect (atom )?format in (Atoms section of )?data file"),                       # 11 columns
    (GOOD.replace("2.648", "-1.0", 1), r"atom 1 has rho = -1 \(must be > 0\)"),
    (GOOD.replace("2.648", "0", 1), r"atom 1 has rho = 0 \(must be > 0\)"),
    (GOOD.replace("2.648 0.0", "2.648 -0.5", 1), r"atom 1 has u = -0.5 \(must be >= 0\)"),
    (GOOD.replace("2.648", "abc", 1), r"Expected floating point parameter"),
])
def test_malformed_data_lines(tmp_path, line, pattern):
    expect_error(read_data_script(line, str(tmp_path)), pattern)


def test_truncated_restart_file_is_an_error(tmp_path):
    lmp = new_lammps()
    lmp.commands_string(block_script(n=3))
    fill_random(lmp)
    rst = str(tmp_path / "full.restart")
    lmp.command(f"write_restart {rst}")
    lmp.close()
    raw = open(rst, "rb").read()
    cut = str(tmp_path / "cut.restart")
    open(cut, "wb").write(raw[: len(raw) // 2])
    expect_error(f"read_restart {cut}\n",
                 by_version(r"Unexpected end of file while reading file '.*cut\.restart'",
                            r"Incomplete or corrupted LAMMPS restart file"))
