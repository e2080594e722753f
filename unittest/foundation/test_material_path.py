"""pair_style asph finds material files by name: as given, in LAMMPS' potentials
folder, in $ASPHTRIBO_POTENTIALS, the installed share dir, or the source tree's
potentials/ (Debian's LAMMPS ignores $LAMMPS_POTENTIALS)."""

import os
import shutil

from asph_testutil import SOURCE, block_script, expect_error, run_lmp

SCRIPT = block_script(n=3, extra="comm_modify vel yes\nasph_shape all 0.5 0.5 0.5 0 0 0 rho 2.648\n"
                      "pair_style asph file {name}\npair_coeff 1 1 7.0\nrun 0\n"
                      'print "shear=$(1.0)"\n')


def test_found_by_name_from_any_folder(tmp_path):
    p = run_lmp(SCRIPT.format(name="SiO2_alpha.asph"), cwd=str(tmp_path))
    assert p.returncode == 0 and "shear=1" in p.out, p.out[-2000:]


def test_found_in_ASPHTRIBO_POTENTIALS(tmp_path, monkeypatch):
    mine = tmp_path / "mats"
    mine.mkdir()
    shutil.copy(os.path.join(SOURCE, "potentials", "SiO2_alpha.asph"), mine / "my.asph")
    monkeypatch.setenv("ASPHTRIBO_POTENTIALS", str(mine))
    p = run_lmp(SCRIPT.format(name="my.asph"), cwd=str(tmp_path))
    assert p.returncode == 0 and "shear=1" in p.out, p.out[-2000:]


def test_missing_file_is_an_error(tmp_path):
    expect_error(SCRIPT.format(name="no_such.asph"),
                 r"pair_style asph: cannot open material file no_such.asph", cwd=str(tmp_path))
