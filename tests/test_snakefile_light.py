"""Reading the Snakefile (and its rules/*.smk) imports no heavy library: a dry run costs
Snakemake's own start-up, not matplotlib's, numba's, scipy's or pandas'."""

import os
import re
import subprocess

import pytest

from tests.helpers import BIN, REPO

pytestmark = pytest.mark.pipeline

HEAVY = ("matplotlib", "numba", "scipy", "pandas")


def imported_top_level(stderr: str) -> set[str]:
    """The top-level packages a `python -X importtime` run imported."""
    return {m.group(1) for m in re.finditer(r"^import time:.*\|\s+([A-Za-z_][\w]*)$", stderr,
                                            re.MULTILINE)}


def test_a_dry_run_imports_no_plotting_numerics_or_tables():
    env = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}",
           "PYTHONPATH": str(REPO)}
    result = subprocess.run([str(BIN / "python"), "-X", "importtime", "-m", "snakemake", "-n",
                             "--cores", "1", "--quiet", "rules"], cwd=REPO, env=env,
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-2000:]
    found = imported_top_level(result.stderr)
    assert "analysis" in found  # the check reads this run's imports
    assert not found & set(HEAVY), sorted(found & set(HEAVY))


def test_the_import_reader_finds_a_heavy_import():
    line = "import time:       669 |     465714 |           pandas"
    assert imported_top_level(line) == {"pandas"}
