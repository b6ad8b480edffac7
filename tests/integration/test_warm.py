"""The warm interpreter (analysis.warm): a step run through its server gives what
the same command gives in a fresh process (outputs, messages, exit status); signals reach it,
a client that goes takes its step with it, and without a usable server the command runs in
its own process."""

import json
import os
import signal
import socket
import subprocess
import sys
import time

import pytest

from analysis import paths, warm

SCENE = str(paths.scene_file("double_container_solitary"))
PY = [sys.executable, "-m", "analysis"]


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """A warm server for this test process (it ends when the process does), its socket and
    its log, once it serves."""
    folder = tmp_path_factory.mktemp("warm")
    address, log = str(folder / "socket"), folder / "warm.log"
    with open(log, "w") as out:
        proc = subprocess.Popen([sys.executable, "-m", "analysis.warm", address,
                                 str(os.getpid())], stdout=out, stderr=subprocess.STDOUT,
                                cwd=paths.REPO)
    deadline = time.monotonic() + 120  # the preload imports the whole stack: seconds
    while "serving" not in log.read_text():
        assert proc.poll() is None, log.read_text()
        assert time.monotonic() < deadline, "the warm server did not start"
        time.sleep(0.2)
    yield address, log
    proc.terminate()
    proc.wait(timeout=20)
    assert not os.path.exists(address)  # its socket removed as it ends


def _run(args, address=None, **kw):
    env = {k: v for k, v in os.environ.items() if k not in (warm.VARIABLE, warm.RECORD_MODULES)}
    if address:
        env[warm.VARIABLE] = address
    return subprocess.run([*PY, *args], env=env, cwd=paths.REPO, capture_output=True,
                          text=True, timeout=300, **kw)


def _forked(log, needle: str) -> list[str]:
    """The server's lines for the children whose command holds needle, and their ends."""
    lines = log.read_text().splitlines()
    pids = [line.split()[2].rstrip(":") for line in lines
            if line.startswith("warm: pid") and needle in line]
    return [line for line in lines if line.startswith(warm.DONE)
            and line.split()[3] in pids]


def _wait_done(log, needle, count=1):
    deadline = time.monotonic() + 30  # the server reaps a finished child within a second
    while len(_forked(log, needle)) < count and time.monotonic() < deadline:
        time.sleep(0.2)
    return _forked(log, needle)


def test_a_step_through_the_server_is_the_fresh_processs(server, tmp_path):
    """The same files (the summary but its wall-clock time, date and output folder), the
    same stderr lines but the timing, the same exit status; the server forked it and logged its
    CPU seconds."""
    address, log = server
    runs = {}
    for name, via in (("fresh", None), ("warm", address)):
        out = tmp_path / name
        done = _run(["reference-run", SCENE, "--out", str(out / "ref"), "--twin-out",
                     str(out / "twin")], via)
        assert done.returncode == 0, done.stderr
        summary = json.loads((out / "ref" / paths.SUMMARY).read_text())
        for volatile in ("wall_clock_s",):
            summary.pop(volatile)
        summary["provenance"].pop("date_utc")
        command = summary["provenance"]["command"]  # the command line, this run's folder
        summary["provenance"]["command"] = command.replace(str(out), "OUT")
        runs[name] = (summary, sorted(p.name for p in out.rglob("*")),
                      [line.rsplit(" in ", 1)[0] for line in done.stderr.splitlines()])
    assert runs["warm"] == runs["fresh"]
    ends = _wait_done(log, str(tmp_path / "warm"))
    assert len(ends) == 1 and " status 0 " in ends[0], log.read_text()
    assert float(ends[0].split(" cpu_s ")[1].split()[0]) > 0


def test_a_bad_input_through_the_server_is_one_line_and_status_2(server, tmp_path):
    address, log = server
    missing = str(tmp_path / "missing.yaml")
    done = _run(["reference-run", missing, "--out", str(tmp_path / "o"), "--twin-out",
                 str(tmp_path / "t")], address)
    assert done.returncode == 2
    assert done.stderr.startswith("error: ") and missing in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()
    assert " status 2 " in _wait_done(log, missing)[0]
    # argparse's own exits (a usage error: 2; --help: 0, on stdout) come back too
    assert _run(["no-such-command"], address).returncode == 2
    helped = _run(["--help"], address)
    assert helped.returncode == 0 and helped.stdout.startswith("usage: python -m analysis")


@pytest.mark.lammps
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGKILL])
def test_a_step_ends_with_its_client(server, tmp_path, signum):
    """SIGTERM, forwarded to the step, and SIGKILL, after which the step finds its client
    gone, both end a LAMMPS run as Ctrl-C does: lmp ended, nothing written, status 130."""
    address, log = server
    out = tmp_path / "run"
    env = {**os.environ, warm.VARIABLE: address}
    client = subprocess.Popen([*PY, "simulate", str(paths.scene_file("double_container_shock")),
                               "--engine", "lammps", "--out", str(out)], env=env,
                              cwd=paths.REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    while not list(_lmp_of(str(out))):
        assert time.monotonic() < deadline and client.poll() is None
        time.sleep(0.2)
    time.sleep(1.0)  # lmp under way
    client.send_signal(signum)
    client.wait(timeout=60)
    if signum == signal.SIGTERM:
        assert client.returncode == 130
    ends = _wait_done(log, str(out))
    assert len(ends) == 1 and " status 130 " in ends[0], log.read_text()
    assert not out.exists()
    assert not list(_lmp_of(str(out)))


def _lmp_of(needle: str):
    """The lmp processes still running whose working folder is under needle's parent."""
    done = subprocess.run(["pgrep", "-a", "lmp"], capture_output=True, text=True)
    for line in done.stdout.splitlines():
        pid = line.split()[0]
        try:
            if os.readlink(f"/proc/{pid}/cwd").startswith(os.path.dirname(needle)):
                yield pid
        except OSError:
            pass


def test_without_a_usable_server_the_command_runs_in_its_own_process(server, tmp_path):
    """A socket that is not there, or a server of another Python (it answers 0): the command
    runs fresh, with the same result."""
    address, _ = server
    done = _run(["reference-run", SCENE, "--out", str(tmp_path / "r"), "--twin-out",
                 str(tmp_path / "t")], str(tmp_path / "no-socket"))
    assert done.returncode == 0 and (tmp_path / "r" / paths.SUMMARY).is_file()
    with socket.socket(socket.AF_UNIX) as sock:
        sock.connect(address)
        socket.send_fds(sock, [b"\0"], [0, 1, 2])
        request = json.dumps({"argv": ["x", "--help"], "cwd": "/", "env": {},
                              "prefix": "/another/python"}).encode()
        sock.sendall(len(request).to_bytes(4, "big") + request)
        assert sock.recv(4) == (0).to_bytes(4, "big")  # refused: run it yourself


def test_the_snakefiles_hooks_start_and_stop_a_server(tmp_path, monkeypatch):
    """start (onstart: local jobs only) names a serving socket in the environment the jobs
    inherit; stop (onsuccess, onerror) ends the server and removes its socket."""
    from types import SimpleNamespace
    monkeypatch.delenv(warm.VARIABLE, raising=False)
    monkeypatch.delenv(warm.RECORD_MODULES, raising=False)
    log = tmp_path / "warm.log"
    warm.start(SimpleNamespace(local_exec=False), log)
    assert warm.VARIABLE not in os.environ and not log.exists()  # a cluster's jobs
    warm.start(SimpleNamespace(local_exec=True), log)
    address = os.environ[warm.VARIABLE]
    try:
        done = _run(["reference-run", SCENE, "--out", str(tmp_path / "r"), "--twin-out",
                     str(tmp_path / "t")], address)
        assert done.returncode == 0, done.stderr
        assert _wait_done(log, str(tmp_path / "r")), log.read_text()  # through the server
    finally:
        warm.stop()
    assert warm.VARIABLE not in os.environ and not os.path.exists(address)


def test_the_preloaded_modules_exist():
    """Each module the server preloads imports (a renamed one would be skipped silently,
    leaving its import to every step)."""
    import importlib
    for name in warm.PRELOAD:
        importlib.import_module(name)
