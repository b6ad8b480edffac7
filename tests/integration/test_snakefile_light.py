"""Reading the Snakefile (and its rules/*.smk) imports no heavy library: a dry run costs
Snakemake's own start-up, not matplotlib's, numba's, scipy's or pandas'.

What Snakemake imports for itself does not count: its SLURM executor plugin (installed for
profiles/slurm) imports pandas when Snakemake starts, before it reads the Snakefile. So the
check reads what the Snakefile's own imports (of analysis) bring in; pandas, already loaded
then, costs the Snakefile nothing here and cannot show among them."""

import re

import pytest

pytestmark = pytest.mark.pipeline

HEAVY = ("matplotlib", "numba", "scipy", "pandas")
# `python -X importtime`: a module's line follows those of the modules it imports, which are
# indented two spaces deeper.
LINE = re.compile(r"^import time:\s+\d+ \|\s+\d+ \|( *)([A-Za-z_][\w.]*)$", re.MULTILINE)


def imported_top_level(stderr: str) -> set[str]:
    """The top-level packages a `python -X importtime` run imported."""
    return {name.split(".")[0] for _, name in LINE.findall(stderr)}


def imported_by(stderr: str, package: str) -> set[str]:
    """The top-level packages first imported while a module of package was being imported."""
    lines = [(len(indent), name.split(".")[0]) for indent, name in LINE.findall(stderr)]
    found = set()
    for i, (depth, name) in enumerate(lines):
        if name == package:
            j = i - 1
            while j >= 0 and lines[j][0] > depth:
                found.add(lines[j][1])
                j -= 1
    return found - {package}


def test_a_dry_run_imports_no_plotting_numerics_or_tables(repo_dry_run):
    assert "analysis" in imported_top_level(repo_dry_run)  # the check reads this run's imports
    found = imported_by(repo_dry_run, "analysis")
    assert "jsonschema" in found  # the reader sees what the Snakefile's imports need
    assert not found & set(HEAVY), sorted(found & set(HEAVY))


def test_the_import_reader_finds_a_heavy_import():
    line = "import time:       669 |     465714 |           pandas"
    assert imported_top_level(line) == {"pandas"}


def test_the_import_reader_tells_the_snakefiles_imports_from_snakemakes():
    lines = ("import time:       669 |     465714 |     pandas\n"  # Snakemake's plugin: not counted
             "import time:       669 |     465714 |   snakemake_executor_plugin_slurm\n"
             "import time:       669 |     465714 | snakemake.scheduling\n"
             "import time:       100 |     200000 |       numba\n"
             "import time:       100 |     300000 |     analysis.engines.reference\n"
             "import time:       100 |     300100 |   analysis.engines\n"
             "import time:       100 |     300200 | analysis\n")
    assert imported_by(lines, "analysis") == {"numba"}
