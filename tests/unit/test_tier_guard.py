"""The unit tier's guard (tests/unit/conftest.py) refuses LAMMPS and Snakemake, in the test's
process and in a Python process the test starts, and finds integration markers."""

import subprocess
import sys

import pytest

from analysis.engines.lammps import run
from tests.helpers import snakemake
from tests.unit.conftest import guard, integration_markers


@pytest.mark.parametrize("args,refused", [
    (["/venv/bin/lmp", "-in", "in.lammps"], True),
    (["mpiexec", "-n", "2", "lmp"], True),
    (["/venv/bin/snakemake", "-n"], True),
    ([sys.executable, "-m", "snakemake", "-n"], True),
    ("cd work && lmp -in in.lammps", True),  # shell=True: a command string
    ([sys.executable, "-m", "analysis", "simulate", "scene.yaml"], False),
    (["git", "ls-files"], False),
])
def test_the_guard_names_lammps_and_snakemake_and_nothing_else(args, refused):
    assert (guard.refused_command(args) is not None) == refused


def test_starting_lmp_here_is_refused(unit_tier_guard):
    with pytest.raises(guard.TierError, match="tests/integration/"):
        subprocess.run([run.executable(), "-help"], capture_output=True)
    assert unit_tier_guard.take() == [f"{run.executable()} -help"]


def test_starting_snakemake_here_is_refused(unit_tier_guard):
    with pytest.raises(guard.TierError):
        snakemake("--version")
    assert [c.split()[-1] for c in unit_tier_guard.take()] == ["--version"]


def test_a_python_process_started_here_is_guarded_too(unit_tier_guard):
    code = "import subprocess; subprocess.run(['lmp', '-help'])"
    child = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert child.returncode != 0 and "TierError" in child.stderr
    assert unit_tier_guard.take() == ["lmp -help"]  # reported although the child failed


def test_an_integration_marker_is_found(request):
    assert integration_markers(request.node) == set()
    request.node.add_marker(pytest.mark.lammps)
    assert integration_markers(request.node) == {"lammps"}
