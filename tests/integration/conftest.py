"""The integration tier (`make test` runs it after tests/unit/): LAMMPS, Snakemake, the
package build, and processes that run the engines. Fixtures read by several test files."""

import pytest

from tests.helpers import snakemake


@pytest.fixture(scope="session")
def repo_dry_run():
    """One dry run of the real Snakefile, every job planned (`-n --forceall --quiet rules`),
    with Python's import times on: its stdout and stderr, for the tests that ask about this
    plan (every scene planned) and about what reading the Snakefile imports."""
    result = snakemake("-n", "--forceall", "--quiet", "rules", env={"PYTHONPROFILEIMPORTTIME": "1"},
                       timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    return result.stdout + result.stderr
