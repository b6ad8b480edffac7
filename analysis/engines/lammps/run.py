"""Running lmp on a rendered work folder.

LAMMPS runs as the ``lmp`` executable of the pip wheel (lammps[mpi]) in the same environment
as Python (its binary, with the MPICH library path its launcher script would set: _wheel_binary);
on several MPI ranks through the ``mpiexec`` of the wheel's MPICH (beside python). It ends
with the driver, however the driver ends (_dies_with, _end). Its log stays beside the outputs; a failure
surfaces LAMMPS' own ERROR line.
"""

import ctypes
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


def _wheel_binary(script: str) -> tuple[str, dict[str, str]] | None:
    """The wheel's lmp binary and its environment, when script is the wheel's bin/lmp.

    That script is Python that runs lammps/lmp with subprocess.call after adding MPICH's
    library folder to LD_LIBRARY_PATH (lammps.executable): a parent-death signal (_dies_with)
    would end the script and leave the binary running, orphaned. So the binary runs
    directly, with the same environment; with LAMMPS plugins installed (the script also
    sets their path), None: the script runs."""
    from importlib import metadata
    try:
        with open(script, "rb") as f:
            if b"lammps.executable" not in f.read(4096):
                return None
        if list(metadata.entry_points(group="lammps.plugins")):
            return None
        binary = next(p.locate() for p in metadata.files("lammps") or ()
                      if str(p) == "lammps/lmp")
        mpi = [p.locate().parent for p in metadata.files("mpich") or ()
               if "libmpi.so" in str(p)]
    except (OSError, StopIteration, metadata.PackageNotFoundError):
        return None
    if not Path(binary).is_file():
        return None
    env = dict(os.environ)
    if mpi:
        env["LD_LIBRARY_PATH"] = os.pathsep.join(
            [v for v in (env.get("LD_LIBRARY_PATH"), str(mpi[0])) if v])
    return str(binary), env


def _lmp() -> tuple[str, dict[str, str] | None]:
    """The lmp to start and its environment (None: the driver's own)."""
    found = _program("lmp", "run 'make test' to build .venv/ with lammps[mpi]")
    return _wheel_binary(found) or (found, None)


def executable() -> str:
    """The lmp of this environment's lammps wheel (its binary), else lmp on PATH."""
    return _lmp()[0]


def mpiexec() -> str:
    """The mpiexec of this environment's MPICH, else mpiexec on PATH."""
    return _program("mpiexec", "run 'make test' to build .venv/ with lammps[mpi], or use ranks=1")


def command(ranks: int = 1) -> list[str]:
    """The command line that runs the work folder's input on ranks MPI ranks."""
    if ranks < 1:
        raise EngineError(f"LAMMPS cannot run on {ranks} MPI ranks; fix: give ranks >= 1")
    lmp = [_lmp()[0], "-in", paths.LAMMPS_INPUT, "-log", paths.LAMMPS_LOG, "-screen", "none",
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


PR_SET_PDEATHSIG = 1  # linux/prctl.h


def _dies_with(driver: int) -> Callable[[], None] | None:
    """The child's preexec_fn on Linux (None elsewhere): the kernel sends it SIGKILL when
    the driver dies, SIGKILL of the driver included, which no handler in the driver can
    do. Its own session keeps lmp out of the terminal's Ctrl-C (the driver ends it, and
    keeps the earlier output) and lets _end kill its whole group. The signal is kept
    across exec but not by lmp's own children: mpiexec's proxies and ranks end when
    mpiexec does (hydra sees its control socket close, ~1 s). It follows the thread that
    started the child, which waits for it (run)."""
    if not sys.platform.startswith("linux"):
        return None
    prctl = ctypes.CDLL(None, use_errno=True).prctl  # looked up before the fork

    def preexec() -> None:
        # prctl fails only on a kernel without it (EINVAL): lmp then runs, ended by _end
        # alone (an exception here would reach the user as a bare SubprocessError)
        prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
        if os.getppid() != driver:  # the driver died before prctl: nothing would signal
            os._exit(1)
    return preexec


FOLLOW_S = 0.5  # how often a running lmp's log is read for its progress


def run(workdir: Path, ranks: int = 1, on_step: Callable[[int], None] | None = None) -> None:
    """Run lmp on the work folder's input on ranks MPI ranks; a failure raises EngineError
    with LAMMPS' ERROR line. on_step(step) is called every FOLLOW_S with the last step of
    its thermo output so far (its log is flushed at each thermo line)."""
    workdir = Path(workdir)
    log_path = workdir / paths.LAMMPS_LOG
    cmd = command(ranks)
    env = _lmp()[1]
    # Its own process group, ended with the driver: a killed or interrupted simulate must
    # not leave lmp (and the MPI processes it starts) running and writing dumps. An error
    # or Ctrl-C ends the group (_end); a SIGKILL of the driver, the parent-death signal.
    proc = subprocess.Popen(cmd, cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True,
                            env=env, preexec_fn=_dies_with(os.getpid()))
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
