"""Running lmp on a rendered work folder.

LAMMPS runs as the command installation.chosen() gives: a user's (--lmp,
GRANULAR_CONTAINERS_LMP, the pipeline configuration), launcher and all, or the ``lmp`` of the
pip wheel (lammps[mpi]) in the same environment as Python (its binary, with the MPICH library
path its launcher script would set), the latter also on several MPI ranks through the
``mpiexec`` of the wheel's MPICH (beside python). It ends with the driver, however the driver
ends (_dies_with, _end). Its log stays beside the outputs; a failure surfaces LAMMPS' own
ERROR line.
"""

import ctypes
import os
import shlex
import signal
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

from analysis import paths
from analysis.engines.lammps import installation
from analysis.errors import EngineError


def executable() -> str:
    """The lmp of this environment's lammps wheel (its binary), else lmp on PATH."""
    return installation.wheel_lmp()[0]


def mpiexec() -> str:
    """The mpiexec of this environment's MPICH, else mpiexec on PATH."""
    return installation.program("mpiexec", "run 'make test' to build .venv/ with lammps[mpi], "
                                "or use ranks=1")


def command(ranks: int = 1, choice: installation.Choice | None = None) -> list[str]:
    """The command line that runs the work folder's input: the chosen LAMMPS command
    (installation.chosen() if None) with the input, log and screen options appended. ranks > 1
    runs the wheel's lmp on that many MPI ranks through the wheel's mpiexec; a command of the
    user's own brings its launcher and ranks in its own line, so it takes ranks = 1 only."""
    if ranks < 1:
        raise EngineError(f"LAMMPS cannot run on {ranks} MPI ranks; fix: give ranks >= 1")
    choice = choice or installation.chosen()
    if ranks > 1 and choice.source != "default":
        raise EngineError(f"ranks={ranks} runs the wheel's lmp through the wheel's mpiexec, not "
                          f"the command {choice.text!r} ({choice.where}); fix: put the launcher "
                          f"and ranks in that command (e.g. 'mpirun -np {ranks} lmp'), or use "
                          "ranks=1")
    lmp = [*choice.words, "-in", paths.LAMMPS_INPUT, "-log", paths.LAMMPS_LOG, "-screen", "none",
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


def last_step(progress_text: str) -> int | None:
    """The last step in the progress file (templates/chain.lmp.j2: a title, then the step a
    line) of a run still being written, from its complete lines; None before the first."""
    for line in reversed(progress_text[:progress_text.rfind("\n") + 1].splitlines()):
        if line.strip().isdigit():
            return int(line)
    return None


FOLLOW_S = 0.5  # how often a running lmp's progress file is read


def run(workdir: Path, ranks: int = 1, on_step: Callable[[int], None] | None = None,
        choice: installation.Choice | None = None) -> None:
    """Run lmp (choice, else installation.chosen()) on the work folder's input on ranks MPI
    ranks; a failure raises EngineError with LAMMPS' ERROR line. on_step(step) is called
    every FOLLOW_S with the last step in its progress file so far (flushed at each line)."""
    workdir = Path(workdir)
    log_path, progress_path = workdir / paths.LAMMPS_LOG, workdir / paths.LAMMPS_PROGRESS
    progress_path.unlink(missing_ok=True)  # a previous run's, until lmp opens its own
    choice = choice or installation.chosen()
    cmd = command(ranks, choice)
    env = choice.env
    # Its own process group, ended with the driver: a killed or interrupted simulate must
    # not leave lmp (and the MPI processes it starts) running and writing dumps. An error
    # or Ctrl-C ends the group (_end); a SIGKILL of the driver, the parent-death signal.
    try:
        proc = subprocess.Popen(cmd, cwd=workdir, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, start_new_session=True,
                                env=env, preexec_fn=_dies_with(os.getpid()))
    except OSError as exc:  # checked before (installation), but gone or changed since
        raise EngineError(f"LAMMPS could not be started in {workdir} ({shlex.join(cmd)}): "
                          f"{exc.strerror or exc}") from None
    try:
        while True:
            try:  # retried after a timeout, communicate loses no output
                _, stderr = proc.communicate(timeout=FOLLOW_S if on_step else None)
                break
            except subprocess.TimeoutExpired:
                step = last_step(progress_path.read_text() if progress_path.exists() else "")
                if step is not None:
                    on_step(step)
    except BaseException:
        _end(proc)
        raise
    log_text = log_path.read_text() if log_path.exists() else ""
    if proc.returncode != 0 or "ERROR" in log_text:
        raise EngineError(f"LAMMPS failed on {workdir / paths.LAMMPS_INPUT} (exit "
                          f"{proc.returncode}): {_lammps_error(log_text, stderr)}; "
                          f"log: {log_path}")
