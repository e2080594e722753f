"""pair_style asph builds its own pair list (clusters of atoms, rebuilt whenever LAMMPS
re-neighbours) instead of asking LAMMPS for one, so each neighbour setting that a
LAMMPS list would apply is either applied by the style itself or refused:

- neigh_modify exclude type I J: honoured, the pairs of those types are not computed;
- pair_style hybrid: a type pair that a later pair_coeff gives to `none` (or, under
  plain hybrid, to another sub-style) is not computed by asph;
- the neighbor skin: the list reaches cutoff + skin; a small skin rebuilt often and a
  large one give the same run;
- neigh_modify one / page / binsize and the neighbor style (bin, nsq): how LAMMPS
  builds and stores its own lists, which the own list does not use: no effect;
- special_bonds: atom_style asph has no bonds, so there is nothing to weight: no effect;
- neigh_modify exclude group / molecule and neigh_modify include: refused with an error.

The geometry: two touching blocks, A (type 1) below B (type 2), under pressure (u > 0),
so that without an exclusion A pushes B up.

Catches: a setting that a LAMMPS user relies on silently ignored by the own list."""

import re

import numpy as np
import pytest

from asph_testutil import expect_error

N = 3    # each block N x N x 2 atoms


def blocks(extra="", pair=None, ntypes=3, n=N):
    """A (type 1, z = 0, 1) and B (type 2, z = 2, 3), n x n x 2 atoms each, one lattice
    spacing apart; type 3 has no atoms. `extra` goes before the run."""
    pair = pair or "pair_style asph shear 100\npair_coeff * * 3.0\n"
    return f"""units micro
atom_style asph
atom_modify map array
boundary f f f
comm_modify vel yes
lattice sc 1.0
region box block -2 {n + 2} -2 {n + 2} -2 6
create_box {ntypes} box
region ra block 0 {n - 0.5} 0 {n - 0.5} -0.5 1.5
region rb block 0 {n - 0.5} 0 {n - 0.5} 1.5 3.5
create_atoms 1 region ra
create_atoms 2 region rb
group A type 1
group B type 2
mass * 1.061
asph_shape all 0.8 0.8 0.8 0 0 0 rho 1.061 u 1.0
velocity B set 0.0 0.0 -0.02
{pair}{extra}
"""


def forces(script, run="run 0 post no", log=None):
    """per-atom forces by atom ID after `run`, and the log text if `log` is a file name"""
    import asphtribo
    args = ["-screen", "none", "-nocite", "-log", log or "none"]
    lmp = asphtribo.lammps(cmdargs=args)
    lmp.commands_string(script + run + "\n")
    ids = np.array(lmp.numpy.extract_atom("id"))
    f = np.array(lmp.numpy.extract_atom("f"))
    types = np.array(lmp.numpy.extract_atom("type"))
    lmp.close()
    order = ids.argsort()
    text = open(log).read() if log else ""
    return ids[order], f[order], types[order], text


def total(f, types, t):
    return f[types == t].sum(axis=0)


@pytest.fixture(scope="module")
def plain():
    return forces(blocks())


@pytest.fixture(scope="module")
def b_alone():
    return forces(blocks("delete_atoms group A compress no\n"))


def test_two_blocks_push_each_other(plain):
    ids, f, types, _ = plain
    fb = total(f, types, 2)
    print("total force on B without exclusion:", fb)
    assert fb[2] > 1e-2 * np.abs(f).max()    # A pushes B up


def test_exclude_type_removes_the_pairs_between_the_blocks(plain, b_alone):
    """with neigh_modify exclude type 1 2 the total force on B is zero (its own pairs
    cancel) and each atom of B feels what it feels with A deleted"""
    ids, f, types, _ = forces(blocks("neigh_modify exclude type 1 2\n"))
    fb = total(f, types, 2)
    scale = np.abs(plain[1]).max()
    print("total force on B with exclude type 1 2:", fb)
    assert np.abs(fb).max() < 1e-12 * scale
    ida, fa, _, _ = b_alone
    sel = np.isin(ids, ida)
    np.testing.assert_allclose(f[sel], fa, rtol=0, atol=1e-12 * scale)


def test_exclude_of_other_types_changes_nothing(plain):
    _, f, _, _ = forces(blocks("neigh_modify exclude type 1 3 exclude type 3 3\n"))
    assert np.array_equal(f, plain[1])


def test_exclude_none_restores_the_pairs(plain):
    _, f, _, _ = forces(blocks("neigh_modify exclude type 1 2\nrun 0 post no\n"
                               "neigh_modify exclude none\n"))
    assert np.array_equal(f, plain[1])


@pytest.mark.parametrize("coeffs", [
    "pair_style hybrid asph shear 100\npair_coeff * * asph 3.0\npair_coeff 1 2 none\n",
    "pair_style hybrid asph shear 100 zero 3.0\npair_coeff * * asph 3.0\npair_coeff 1 2 zero\n",
], ids=["hybrid none", "hybrid zero"])
def test_hybrid_pair_given_away_is_not_computed(coeffs, plain, b_alone):
    """pair_coeff * * asph, then the cross pair to none (or, under plain hybrid, to
    zero): asph no longer computes it"""
    ids, f, types, _ = forces(blocks(pair=coeffs))
    scale = np.abs(plain[1]).max()
    assert np.abs(total(f, types, 2)).max() < 1e-12 * scale
    ida, fa, _, _ = b_alone
    np.testing.assert_allclose(f[np.isin(ids, ida)], fa, rtol=0, atol=1e-12 * scale)


def test_hybrid_overlay_keeps_the_pair(plain):
    """under hybrid/overlay a second sub-style on the pair adds to asph: unchanged"""
    coeffs = ("pair_style hybrid/overlay asph shear 100 zero 3.0\npair_coeff * * asph 3.0\n"
              "pair_coeff 1 2 zero\n")
    _, f, _, _ = forces(blocks(pair=coeffs))
    np.testing.assert_allclose(f, plain[1], rtol=0, atol=1e-13 * np.abs(plain[1]).max())


def cluster_pairs(text):
    return int(re.search(r"pair_style asph: (\d+) cluster pairs", text).group(1))


def test_skin_sets_the_list_reach_and_a_moving_run_is_the_same(tmp_path):
    """the list reaches cutoff + skin (more cluster pairs with a larger skin, logged),
    and 40 steps of B moving into A give the same forces with skin 0.1 (rebuilt as
    often as needed) as with skin 2"""
    run = "fix int all asph\ntimestep 0.002\nrun 40 post no"
    out = {}
    for skin in (0.1, 2.0):
        settings = f"neighbor {skin} bin\nneigh_modify every 1 delay 0 check yes\n"
        out[skin] = forces(blocks(settings, n=6), run=run, log=str(tmp_path / f"log.{skin}"))
    n_small, n_large = cluster_pairs(out[0.1][3]), cluster_pairs(out[2.0][3])
    print("cluster pairs: skin 0.1:", n_small, " skin 2.0:", n_large)
    assert n_large > n_small
    f_small, f_large = out[0.1][1], out[2.0][1]
    np.testing.assert_allclose(f_small, f_large, rtol=0, atol=1e-10 * np.abs(f_large).max())


@pytest.mark.parametrize("setting", [
    "neigh_modify one 5 page 50",         # far fewer than the neighbours of an atom
    "special_bonds lj/coul 0.0 0.0 0.0",  # no bonds in atom_style asph
    "neigh_modify binsize 0.7",           # how LAMMPS bins for its own lists
    "neighbor 0.1 nsq",                   # the same skin, another LAMMPS list algorithm
])
def test_settings_that_do_not_apply_change_nothing(setting, plain):
    _, f, _, _ = forces(blocks(setting + "\n"))
    assert np.array_equal(f, plain[1])


@pytest.mark.parametrize("extra, pattern", [
    ("neigh_modify exclude group A B\nrun 0",
     r"pair_style asph does not support neigh_modify exclude group .*exclude type I J"),
    ("neigh_modify exclude molecule/intra all\nrun 0",
     r"exclude molecule requires atom attribute molecule|pair_style asph does not support "
     r"neigh_modify exclude molecule"),
], ids=["exclude group", "exclude molecule"])
def test_refused_forms(extra, pattern):
    expect_error(blocks(extra + "\n"), pattern)


def test_include_group_is_refused():
    expect_error(blocks("atom_modify first B\nneigh_modify include B\nrun 0\n"),
                 r"pair_style asph does not support neigh_modify include")
