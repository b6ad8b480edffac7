"""Running lmp on a rendered work folder.

LAMMPS runs as the ``lmp`` executable of the pip wheel (lammps[mpi]) in the same environment
as Python, which sets up its own MPICH library path. Its log stays beside the outputs; a
failure surfaces LAMMPS' own ERROR line.
"""

import shutil
import subprocess
import sys
from pathlib import Path

from analysis import paths
from analysis.errors import EngineError


def executable() -> str:
    """The lmp of this environment's lammps wheel (beside python), else lmp on PATH."""
    beside = Path(sys.executable).parent / "lmp"
    found = str(beside) if beside.exists() else shutil.which("lmp")
    if not found:
        raise EngineError("LAMMPS executable 'lmp' not found beside the Python interpreter or "
                          "on PATH; fix: run 'make test' to build .venv/ with lammps[mpi]")
    return found


def _lammps_error(log_text: str, stderr: str) -> str:
    lines = [ln.strip() for ln in (log_text + "\n" + stderr).splitlines() if "ERROR" in ln]
    return lines[0] if lines else (stderr.strip().splitlines() or ["(no error text)"])[-1]


def run(workdir: Path) -> None:
    """Run lmp on the work folder's input; a failure raises EngineError with LAMMPS' ERROR line."""
    workdir = Path(workdir)
    cmd = [executable(), "-in", paths.LAMMPS_INPUT, "-log", paths.LAMMPS_LOG, "-screen", "none",
           "-nocite"]
    proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True)
    log_path = workdir / paths.LAMMPS_LOG
    log_text = log_path.read_text() if log_path.exists() else ""
    if proc.returncode != 0 or "ERROR" in log_text:
        raise EngineError(f"LAMMPS failed on {workdir / paths.LAMMPS_INPUT} (exit "
                          f"{proc.returncode}): {_lammps_error(log_text, proc.stderr)}; "
                          f"log: {log_path}")
