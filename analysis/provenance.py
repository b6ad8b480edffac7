"""Where an output came from: the code's version, the versions of the tools that computed
it, the SHA-256 of the input files it was computed from, the command line and the UTC date.
Every summary.json and comparison.json carries it (key ``provenance``)."""

import hashlib
import subprocess
import sys
import tomllib
from datetime import UTC, datetime
from functools import cache
from importlib import metadata
from pathlib import Path

from analysis import paths

DISTRIBUTION = "granular-containers"  # the package's name in pyproject.toml
TOOLS = ("lammps", "numba", "numpy", "scipy", "pandas", "MDAnalysis", "h5py", "snakemake")


@cache
def package_version() -> str | None:
    """The version in pyproject.toml (its one home): read from the installed distribution's
    metadata, or from pyproject.toml itself in a source checkout (where an installed copy of
    the package, if any, may be older than the code that runs); None for a bare copy of the
    code that is neither."""
    if not paths.INSTALLED and (paths.REPO / "pyproject.toml").is_file():
        return tomllib.loads((paths.REPO / "pyproject.toml").read_text())["project"]["version"]
    try:
        return metadata.version(DISTRIBUTION)
    except metadata.PackageNotFoundError:
        return None


@cache
def code_version() -> dict:
    """The package's version and, in a source checkout, the git commit and whether the tree
    has uncommitted changes (an installed package is not a work tree: a virtualenv inside
    some repository would otherwise report that repository's commit)."""
    version = {"package_version": package_version()}
    if paths.INSTALLED:
        return version
    try:
        commit = subprocess.run(["git", "-C", str(paths.REPO), "rev-parse", "HEAD"],
                                capture_output=True, text=True, timeout=10, check=True)
        status = subprocess.run(["git", "-C", str(paths.REPO), "status", "--porcelain",
                                 "--untracked-files=no"], capture_output=True, text=True,
                                timeout=10, check=True)
        return {**version, "git_commit": commit.stdout.strip(),
                "dirty": bool(status.stdout.strip())}
    except (OSError, subprocess.SubprocessError):
        return version


@cache
def tool_versions() -> dict:
    found = {"python": sys.version.split()[0]}
    for tool in TOOLS:
        try:
            found[tool] = metadata.version(tool)
        except metadata.PackageNotFoundError:
            found[tool] = None
    return found


def sha256(path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def record(*inputs, lammps: dict | None = None) -> dict:
    """The provenance of an output computed from these input files; lammps, the record of the
    LAMMPS that ran (analysis.engines.lammps.installation: command, resolved path, version,
    where the choice came from), under the key ``lammps`` when given (``versions`` names the
    installed lammps wheel, which need not be the LAMMPS that ran)."""
    found = {"code": code_version(), "versions": tool_versions(),
             "inputs": {str(p): sha256(p) for p in inputs if p is not None and Path(p).is_file()},
             "command": " ".join(sys.argv),
             "date_utc": datetime.now(UTC).isoformat(timespec="seconds")}
    if lammps is not None:
        found["lammps"] = lammps
    return found
