"""Where an output came from: the code's version, the versions of the tools that computed
it, the SHA-256 of the input files it was computed from, the command line and the UTC date.
Every summary.json and comparison.json carries it (key ``provenance``)."""

import hashlib
import subprocess
import sys
from datetime import UTC, datetime
from functools import cache
from importlib import metadata
from pathlib import Path

from analysis import paths

TOOLS = ("lammps", "numba", "numpy", "scipy", "pandas", "MDAnalysis", "snakemake")


@cache
def code_version() -> dict:
    """The git commit of the repository and whether its tree has uncommitted changes, or the
    installed package's version when the code is not in a git work tree."""
    try:
        commit = subprocess.run(["git", "-C", str(paths.REPO), "rev-parse", "HEAD"],
                                capture_output=True, text=True, timeout=10, check=True)
        status = subprocess.run(["git", "-C", str(paths.REPO), "status", "--porcelain",
                                 "--untracked-files=no"], capture_output=True, text=True,
                                timeout=10, check=True)
        return {"git_commit": commit.stdout.strip(), "dirty": bool(status.stdout.strip())}
    except (OSError, subprocess.SubprocessError):
        try:
            return {"package_version": metadata.version("granular-containers")}
        except metadata.PackageNotFoundError:
            return {"package_version": None}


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


def record(*inputs) -> dict:
    """The provenance of an output computed from these input files."""
    return {"code": code_version(), "versions": tool_versions(),
            "inputs": {str(p): sha256(p) for p in inputs if p is not None and Path(p).is_file()},
            "command": " ".join(sys.argv),
            "date_utc": datetime.now(UTC).isoformat(timespec="seconds")}
