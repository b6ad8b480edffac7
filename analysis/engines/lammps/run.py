"""Running lmp on a rendered work folder.

LAMMPS runs as the ``lmp`` executable of the pip wheel (lammps[mpi]) in the same environment
as Python, which sets up its own MPICH library path; on several MPI ranks through the
``mpiexec`` of the wheel's MPICH (beside python). Its log stays beside the outputs; a failure
surfaces LAMMPS' own ERROR line.
"""

import os
import shutil
import signal
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

from analysis import paths
from analysis.engines.lammps import thermo_rows
from analysis.errors import EngineError


def _program(name: str, fix: str) -> str:
    """name beside the Python interpreter (this environment's wheels), else on PATH."""
    beside = Path(sys.executable).parent / name
    found = str(beside) if beside.exists() else shutil.which(name)
    if not found:
        raise EngineError(f"'{name}' not found beside the Python interpreter or on PATH; "
                          f"fix: {fix}")
    return found


def executable() -> str:
    """The lmp of this environment's lammps wheel, else lmp on PATH."""
    return _program("lmp", "run 'make test' to build .venv/ with lammps[mpi]")


def mpiexec() -> str:
    """The mpiexec of this environment's MPICH, else mpiexec on PATH."""
    return _program("mpiexec", "run 'make test' to build .venv/ with lammps[mpi], or use ranks=1")


def command(ranks: int = 1) -> list[str]:
    """The command line that runs the work folder's input on ranks MPI ranks."""
    if ranks < 1:
        raise EngineError(f"LAMMPS cannot run on {ranks} MPI ranks; fix: give ranks >= 1")
    lmp = [executable(), "-in", paths.LAMMPS_INPUT, "-log", paths.LAMMPS_LOG, "-screen", "none",
           "-nocite"]
    return lmp if ranks == 1 else [mpiexec(), "-n", str(ranks), *lmp]


def _lammps_error(log_text: str, stderr: str) -> str:
    lines = [ln.strip() for ln in (log_text + "\n" + stderr).splitlines() if "ERROR" in ln]
    return lines[0] if lines else (stderr.strip().splitlines() or ["(no error text)"])[-1]


def _end(proc: subprocess.Popen) -> None:
    """Terminate lmp's process group, then kill it if it has not ended within 5 s."""
    for sig, wait in ((signal.SIGTERM, 5.0), (signal.SIGKILL, None)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(wait)
            return
        except subprocess.TimeoutExpired:
            continue


FOLLOW_S = 0.5  # how often a running lmp's log is read for its progress


def run(workdir: Path, ranks: int = 1, on_step: Callable[[int], None] | None = None) -> None:
    """Run lmp on the work folder's input on ranks MPI ranks; a failure raises EngineError
    with LAMMPS' ERROR line. on_step(step) is called every FOLLOW_S with the last step of
    its thermo output so far (its log is flushed at each thermo line)."""
    workdir = Path(workdir)
    log_path = workdir / paths.LAMMPS_LOG
    cmd = command(ranks)
    # Its own process group, ended with the driver: a killed or interrupted simulate must
    # not leave lmp (and the MPI processes it starts) running and writing dumps.
    proc = subprocess.Popen(cmd, cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    try:
        while True:
            try:  # retried after a timeout, communicate loses no output
                _, stderr = proc.communicate(timeout=FOLLOW_S if on_step else None)
                break
            except subprocess.TimeoutExpired:
                rows = thermo_rows(log_path.read_text() if log_path.exists() else "")[1]
                if rows:
                    on_step(int(rows[-1][0]))
    except BaseException:
        _end(proc)
        raise
    log_text = log_path.read_text() if log_path.exists() else ""
    if proc.returncode != 0 or "ERROR" in log_text:
        raise EngineError(f"LAMMPS failed on {workdir / paths.LAMMPS_INPUT} (exit "
                          f"{proc.returncode}): {_lammps_error(log_text, stderr)}; "
                          f"log: {log_path}")
