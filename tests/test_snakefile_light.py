"""Reading the Snakefile (and its rules/*.smk) imports no heavy library: a dry run costs
Snakemake's own start-up, not matplotlib's, numba's, scipy's or pandas' (beyond what Snakemake
and its plugins import for themselves)."""

import os
import re
import subprocess

import pytest

from tests.helpers import BIN, REPO

pytestmark = pytest.mark.pipeline

HEAVY = {"matplotlib", "numba", "scipy", "pandas"}
TRIVIAL = 'rule all:\n    output: "a"\n    shell: "touch a"\n'  # a Snakefile that imports nothing


def imported_top_level(stderr: str) -> set[str]:
    """The top-level packages a `python -X importtime` run imported."""
    return {m.group(1) for m in re.finditer(r"^import time:.*\|\s+([A-Za-z_]\w*)$", stderr,
                                            re.MULTILINE)}


def dry_run_imports(folder) -> set[str]:
    env = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}",
           "PYTHONPATH": str(REPO)}
    result = subprocess.run([str(BIN / "python"), "-X", "importtime", "-m", "snakemake", "-n",
                             "--cores", "1", "--quiet", "rules"], cwd=folder, env=env,
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-2000:]
    return imported_top_level(result.stderr)


def test_a_dry_run_imports_no_plotting_numerics_or_tables(tmp_path):
    (tmp_path / "Snakefile").write_text(TRIVIAL)
    snakemake_own = dry_run_imports(tmp_path)  # what Snakemake and its plugins bring
    found = dry_run_imports(REPO)
    assert "analysis" in found and "analysis" not in snakemake_own  # the check reads the run
    assert not (found - snakemake_own) & HEAVY, sorted((found - snakemake_own) & HEAVY)


def test_the_import_reader_finds_a_heavy_import():
    line = "import time:       669 |     465714 |           pandas"
    assert imported_top_level(line) == {"pandas"}
