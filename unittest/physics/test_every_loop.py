"""The physics tests of laws on every vector loop of pair_style asph that the CPU can
run. The other physics tests run with the default loop (isa auto, the widest); here the
laws' tests run again in a child pytest whose pair_style lines say `isa avx2`, then
`isa baseline` (asph_testutil.TEST_ISA), in both precisions (their own `prec`
parameter), with the same bounds. A loop the CPU lacks is a LAMMPS error
(test_vector_loops.py), so a child that passes ran the loop it asked for.

Catches: a loop compiled for one instruction set that breaks a law (momentum with two
masses, the pair rates against the model equations, the affine velocity gradient and
continuity, the Jaumann rotation of S and G) that the default loop keeps."""

import os
import subprocess
import sys

import pytest

from asph_testutil import clean_env, isa_params

HERE = os.path.dirname(os.path.abspath(__file__))
# (a selection, for time: the rest of these files and test_shear_wave.py depend on the
# loop only through the same pair rates)
LAWS = ["test_conservation.py::test_momentum_conserved", "test_pair_reference.py",
        "test_kinematics.py::test_affine_velocity_gradient_and_continuity",
        "test_kinematics.py::test_jaumann_rigid_rotation"]


@pytest.mark.parametrize("isa", isa_params(default_too=False))
def test_laws_on_every_loop(isa):
    p = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"] +
                       [os.path.join(HERE, t) for t in LAWS], cwd=HERE, capture_output=True,
                       text=True, timeout=600, env={**clean_env(), "ASPHTRIBO_TEST_ISA": isa})
    out = p.stdout + p.stderr
    print(out.strip().splitlines()[-1])
    assert p.returncode == 0, out[-4000:]
    assert " passed" in out and "failed" not in out and "skipped" not in out, out[-2000:]
