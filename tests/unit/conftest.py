"""The unit tier (`make test-fast`): pure Python, numba allowed, run in the pytest process (a
`python -m analysis` process only to see bad input refused); no LAMMPS and no Snakemake.
Every test here runs under a guard that fails it if it carries an integration marker or if
it, or a Python process it starts, starts lmp, mpiexec or snakemake (guard/sitecustomize.py),
so that the tier cannot silently grow slow."""

import importlib.util
import os
import subprocess
from pathlib import Path

import pytest

GUARD_DIR = Path(__file__).parent / "guard"
_spec = importlib.util.spec_from_file_location("unit_tier_guard", GUARD_DIR / "sitecustomize.py")
guard = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(guard)

# The markers of tests that belong in tests/integration/ (pyproject.toml describes them).
INTEGRATION_MARKERS = {"lammps", "lammps_system", "pipeline", "slurm", "slow"}


def integration_markers(node) -> set[str]:
    return INTEGRATION_MARKERS & {mark.name for mark in node.iter_markers()}


class Refused:
    """The commands the guard refused during one test (here, or in the processes it started)."""

    def __init__(self, path: Path):
        self.path, self.here = path, []

    def take(self) -> list[str]:
        """The refused commands so far, forgotten (a test of the guard expects them)."""
        taken = self.here + (self.path.read_text().splitlines() if self.path.exists() else [])
        self.here.clear()
        self.path.unlink(missing_ok=True)
        return taken


@pytest.fixture(scope="package", autouse=True)
def _guarded_processes(tmp_path_factory):
    """The guard, from before the first fixture of the tier to after its last test."""
    refused = Refused(tmp_path_factory.mktemp("unit_tier") / "refused.txt")
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(subprocess.Popen, "_execute_child",
                      guard.guarded(subprocess.Popen._execute_child, refused.here.append))
        patch.setenv(guard.REFUSED_FILE, str(refused.path))
        patch.setenv("PYTHONPATH", os.pathsep.join(
            [str(GUARD_DIR), *filter(None, [os.environ.get("PYTHONPATH")])]))
        yield refused


@pytest.fixture(autouse=True)
def captured_lmp_help(monkeypatch):
    """`lmp -h` answered by the wheel's captured output (tests/lmp_help/): code that asks which
    LAMMPS runs (the render step, simulate --engine lammps before it runs) starts no lmp here."""
    from analysis.engines.lammps import installation
    text = (Path(__file__).parents[1] / "lmp_help" / "wheel_22Jul2025.txt").read_text()
    monkeypatch.setattr(installation, "_help_text", lambda words, env: (0, text))


@pytest.fixture(autouse=True)
def unit_tier_guard(request, _guarded_processes):
    """Fails the test if it is marked for the integration tier or started what the guard
    refused (in its set-up, its call or its teardown)."""
    marks = integration_markers(request.node)
    if marks:
        pytest.fail(f"marked {', '.join(sorted(marks))}: the test belongs in tests/integration/")
    yield _guarded_processes
    started = _guarded_processes.take()
    if started:
        pytest.fail(f"started {started}: tests/unit/ runs no LAMMPS and no Snakemake; move the "
                    "test to tests/integration/", pytrace=False)
