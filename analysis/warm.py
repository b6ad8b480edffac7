"""A warm interpreter for the pipeline's steps: one server process that has imported the
scientific stack and the project once, and forks a child for each `python -m analysis`
command a Snakemake job runs, so that no job pays the imports itself (numpy, scipy, pandas,
numba, MDAnalysis, h5py, matplotlib: 2-3 s of CPU in a fresh process, for jobs whose own
work often takes less).

- The Snakefile starts the server (``start``, from its onstart hook: local execution only,
  never in a dry run, and not when inputs/pipeline.yaml says ``warm_interpreter: false``) on
  a Unix socket in a folder of its own under the temporary directory, and names the socket
  in GRANULAR_CONTAINERS_WARM, which its jobs inherit; onsuccess and onerror stop it
  (``stop``), and it ends by itself once the Snakemake process that started it is gone.
- ``python -m analysis ...`` (analysis/__main__.py) asks the server first (``delegate``):
  it sends its standard streams (their file descriptors, SCM_RIGHTS), then its arguments,
  working directory and environment. The server forks; the child takes them over, runs
  analysis.cli.main as a fresh process would, and sends back its exit status. The client
  forwards SIGTERM, SIGINT and SIGHUP to the child (whose own handlers end lmp and remove
  the staged outputs, as on Ctrl-C), and the child terminates itself if the client goes.
- The command runs in its own process, as without a server, when there is no server (the
  variable unset, the socket gone), when the server runs another Python (a conda
  environment's job), and when ANALYSIS_RECORD_MODULES is set (the pipeline tests record
  the modules a step imports, which a forked child of a server that imported them all
  cannot tell).

Import-time settings come from the server's environment (Snakemake's, which the jobs
inherit too); everything a step reads from its environment when it runs is the client's.
"""

import json
import os
import re
import signal
import socket
import struct
import sys
import time

from analysis.paths import RECORD_MODULES

VARIABLE = "GRANULAR_CONTAINERS_WARM"  # the socket's path, for the jobs
_INT = struct.Struct("!i")
FORWARDED = (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)
BIND_TIMEOUT_S = 10.0  # start waits this long at most for the server's socket
LOST = 1  # the exit status when the child ended without sending one (killed)


def _read(sock, size: int) -> bytes:
    """size bytes from sock; fewer only if it closed first."""
    data = b""
    while len(data) < size:
        chunk = sock.recv(size - len(data))
        if not chunk:
            break
        data += chunk
    return data


def _read_int(sock) -> int | None:
    data = _read(sock, _INT.size)
    return _INT.unpack(data)[0] if len(data) == _INT.size else None


# ---- the client: analysis/__main__.py


def delegate(argv: list[str]) -> int | None:
    """The exit status of the command (argv, after the program) run by the warm server, or
    None if it must run in this process (no server, another Python, modules recorded)."""
    address = os.environ.get(VARIABLE)
    if not address or os.environ.get(RECORD_MODULES):
        return None
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    try:
        sock.connect(address)
        socket.send_fds(sock, [b"\0"], [0, 1, 2])
        request = json.dumps({"argv": [sys.argv[0], *argv], "cwd": os.getcwd(),
                              "env": dict(os.environ), "prefix": sys.prefix}).encode()
        sock.sendall(_INT.pack(len(request)) + request)
        child = _read_int(sock)
    except OSError:
        sock.close()
        return None
    if not child:  # refused (another Python) or the server went before forking
        sock.close()
        return None

    def forward(signum, frame):
        try:
            os.kill(child, signum)
        except ProcessLookupError:
            pass

    for signum in FORWARDED:
        signal.signal(signum, forward)
    status = _read_int(sock)
    sock.close()
    if status is None:
        print(f"error: the warm interpreter's process for this step (pid {child}) ended "
              "without an exit status (killed?); fix: rerun the step, or set "
              "warm_interpreter: false in inputs/pipeline.yaml", file=sys.stderr)
        return LOST
    return status


# ---- the server


PRELOAD = ("numpy", "scipy.integrate", "scipy.ndimage", "scipy.signal", "scipy.stats",
           "pandas", "numba", "h5py", "MDAnalysis", "jinja2", "matplotlib.pyplot",
           "analysis.cli", "analysis.pipeline.steps", "analysis.runner",
           "analysis.engines.reference", "analysis.engines.adaptive", "analysis.engines.batch",
           "analysis.engines.trajectory", "analysis.engines.lammps.dumps",
           "analysis.engines.lammps.render", "analysis.engines.lammps.run",
           "analysis.measure.compare", "analysis.measure.observables",
           "analysis.measure.results", "analysis.paper.claims", "analysis.plots.scene",
           "analysis.report.document", "analysis.report.html")


def preload() -> None:
    """Import what the steps import, once for every child. The numba kernels are not loaded
    here: in a fresh clone that would compile them before the first job could start (9.3 s on
    one core, measured: the reference kernel's undamped and damped versions and the adaptive
    integrator's functions); each child loads the ones it runs, from numba's cache once the
    first has compiled them."""
    import importlib

    import matplotlib
    matplotlib.use("Agg")
    for name in PRELOAD:
        try:
            importlib.import_module(name)
        except ImportError:  # a module renamed: its step imports it itself
            pass


DONE = "warm: done"  # a finished child's line in the server's log (finished_steps)
_DONE = re.compile(rf"^{DONE} pid \d+ step (\S+) status -?\d+ cpu_s (\S+) peak_mb (\S+)$")


def finished_steps(log) -> list[tuple[str, float, float]]:
    """(step, CPU s, peak resident MB) of each child the server's log says finished."""
    return [(found[1], float(found[2]), float(found[3]))
            for found in map(_DONE.match, open(log).read().splitlines()) if found]


def _reap(started: dict) -> None:
    """Wait for the children that have ended, and log each one's step, exit status, CPU
    seconds and peak resident memory: the kernel's accounting (wait4) of the child and of the
    processes it waited for (lmp included). started: pid -> step, of the children running."""
    try:
        while True:
            pid, status, usage = os.wait4(-1, os.WNOHANG)
            if not pid:
                return
            print(f"{DONE} pid {pid} step {started.pop(pid, '?')} status "
                  f"{os.waitstatus_to_exitcode(status)} cpu_s "
                  f"{usage.ru_utime + usage.ru_stime:.3f} peak_mb {usage.ru_maxrss / 1024:.1f}",
                  flush=True)
    except ChildProcessError:
        pass


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # alive, another user's
        pass
    return True


def serve(address: str, parent: int) -> None:
    """Answer clients on the Unix socket address until SIGTERM, or until process parent has
    gone."""
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    listener.bind(address)  # before preloading: clients wait in the backlog, not run cold
    listener.listen(64)
    listener.settimeout(1.0)
    running, started = [True], {}
    signal.signal(signal.SIGTERM, lambda signum, frame: running.__setitem__(0, False))
    preload()
    print(f"warm: serving on {address} for pid {parent}", flush=True)
    try:
        while running[0] and _alive(parent):
            _reap(started)
            try:
                conn, _ = listener.accept()
            except (TimeoutError, InterruptedError):
                continue
            _answer(conn, listener, started)
    finally:
        listener.close()
        until = time.monotonic() + 5.0
        while started and time.monotonic() < until:  # the last children's lines
            time.sleep(0.1)
            _reap(started)
        try:
            os.unlink(address)
        except FileNotFoundError:
            pass


def _answer(conn, listener, started: dict) -> None:
    """Fork a child for one client, or refuse it (another Python) or drop it (it sent
    nothing whole within 10 s)."""
    fds = []
    try:
        conn.settimeout(10.0)
        _, fds, _, _ = socket.recv_fds(conn, 1, 3)
        size = _read_int(conn)
        request = json.loads(_read(conn, size)) if size else None
        if len(fds) != 3 or request is None or request["prefix"] != sys.prefix:
            conn.sendall(_INT.pack(0))
            return
        sys.stdout.flush()
        sys.stderr.flush()
        child = os.fork()
        if child == 0:
            listener.close()
            _child(conn, fds, request)  # never returns
        started[child] = request["argv"][1] if len(request["argv"]) > 1 else "-"
        print(f"warm: pid {child}: {' '.join(request['argv'][1:])}", flush=True)
    except (OSError, ValueError):
        pass
    finally:
        for fd in fds:
            os.close(fd)
        conn.close()


def _child(conn, fds, request) -> None:
    """Run the client's command as the client would have, send its exit status, exit."""
    import threading
    import traceback
    status, finished = LOST, threading.Event()
    try:
        os.setsid()
        for target, fd in enumerate(fds):
            os.dup2(fd, target)
            os.close(fd)
        fds.clear()
        sys.stdin = open(0, closefd=False)
        sys.stdout = open(1, "w", closefd=False)  # line-buffered on a terminal, as at start-up
        sys.stderr = open(2, "w", buffering=1, closefd=False, errors="backslashreplace")
        os.chdir(request["cwd"])
        os.environ.clear()
        os.environ.update(request["env"])
        sys.argv = request["argv"]
        signal.signal(signal.SIGINT, signal.default_int_handler)
        for signum in (signal.SIGTERM, signal.SIGHUP):
            signal.signal(signum, signal.SIG_DFL)
        conn.settimeout(None)
        conn.sendall(_INT.pack(os.getpid()))
        threading.Thread(target=_watch, args=(conn, finished), daemon=True).start()
        status = _main()
    except BaseException:
        traceback.print_exc()
    finally:
        finished.set()  # before the status: the client closes once it has it
        try:
            sys.stdout.flush()
            sys.stderr.flush()
            conn.sendall(_INT.pack(status))
        except (OSError, ValueError):
            pass
        os._exit(status)


def _watch(conn, finished) -> None:
    """End this child as SIGTERM does once its client has gone before the step finished (the
    client sends nothing after its request: a read returns only when it closes)."""
    try:
        conn.recv(1)
    except OSError:
        pass
    if not finished.is_set():
        os.kill(os.getpid(), signal.SIGTERM)


def _main() -> int:
    """analysis.cli.main's exit status, as analysis/__main__.py gives it."""
    from analysis.cli import main
    try:
        return main(prog="python -m analysis")
    except SystemExit as exc:  # argparse: --help, a usage error
        if exc.code is None or isinstance(exc.code, int):
            return exc.code or 0
        print(exc.code, file=sys.stderr)
        return 1


# ---- the Snakefile's hooks

_server = None


def start(workflow, log) -> None:
    """Start the server for this Snakemake process (its onstart hook), jobs run locally."""
    global _server
    import subprocess
    import tempfile
    if not workflow.local_exec or os.environ.get(VARIABLE) or os.environ.get(RECORD_MODULES):
        return  # a cluster's jobs, a server already named, or no client would use it
    folder = tempfile.mkdtemp(prefix="granular-warm-")
    address = os.path.join(folder, "socket")
    os.makedirs(os.path.dirname(str(log)), exist_ok=True)
    with open(log, "w") as out:
        _server = subprocess.Popen(
            [sys.executable, "-m", "analysis.warm", address, str(os.getpid())],
            stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
            start_new_session=True)
    # The server binds its socket before it preloads (well under a second): the first jobs
    # then wait in its backlog instead of finding no socket and running cold.
    until = time.monotonic() + BIND_TIMEOUT_S
    while not os.path.exists(address) and _server.poll() is None and time.monotonic() < until:
        time.sleep(0.02)
    os.environ[VARIABLE] = address


def stop() -> None:
    """Stop the server this process started (onsuccess, onerror) and remove its socket."""
    global _server
    address = os.environ.pop(VARIABLE, None)
    if _server is None:
        return
    _server.terminate()
    try:
        _server.wait(timeout=10)
    except Exception:
        _server.kill()
    _server = None
    if address:
        import shutil
        shutil.rmtree(os.path.dirname(address), ignore_errors=True)


if __name__ == "__main__":
    serve(sys.argv[1], int(sys.argv[2]))
