"""Faults. An interrupted or killed run leaves --out as it was (the earlier complete
set), stops within a second, and leaves no LAMMPS process behind."""

import json
import signal
import subprocess
import sys
import time

import psutil
import pytest

from analysis.paths import REPO, SCENES

SCENE = SCENES / "uniform_steel_solitary.yaml"


@pytest.fixture
def start():
    """Popen of `simulate SCENE --out OUT *extra`; whatever a test leaves running is killed
    after it (a failed test must not leave a 2e8-step run loading the machine for the next)."""
    started = []

    def popen(out, *extra):
        # SIGINT as at a terminal: a job started in the background (`pytest &`) inherits it
        # ignored, and Python then installs no Ctrl-C handler
        started.append(subprocess.Popen([sys.executable, "-m", "analysis", "simulate", str(SCENE),
                                         "--out", str(out), *extra], cwd=REPO,
                                        stderr=subprocess.PIPE, text=True,
                                        preexec_fn=lambda: signal.signal(signal.SIGINT,
                                                                         signal.SIG_DFL)))
        return started[-1]
    yield popen
    for proc in started:
        for child in psutil.Process(proc.pid).children(recursive=True) if proc.poll() is None else ():
            child.kill()
        proc.kill()
        proc.wait()


# How long a started `simulate` may take to reach its run (it imports the engines and reads
# the scene first): 1-5 s here; with other jobs loading both cores (load 5-6), lmp was not
# up after 30 s, and a SIGINT sent 3 s after the start came before Python's handler.
START_S = 120


def _until(started, proc, what: str) -> None:
    """Wait until started() is true; fail if proc ends first or START_S pass."""
    deadline = time.monotonic() + START_S
    while not started():
        assert proc.poll() is None, proc.stderr.read()
        assert time.monotonic() < deadline, f"{what} did not start within {START_S} s"
        time.sleep(0.1)


def _wait_until_running(proc, out):
    """Until simulate has staged the folder that will replace out (files.staged_dir: its run
    starts next), then one second more: the run is under way."""
    _until(lambda: any(out.parent.glob(f".{out.name}.new-*")), proc, "the run")
    time.sleep(1.0)
    assert proc.poll() is None, proc.stderr.read()


def test_ctrl_c_stops_a_long_reference_run_and_keeps_the_earlier_output(tmp_path, start):
    out = tmp_path / "out"
    first = subprocess.run([sys.executable, "-m", "analysis", "simulate", str(SCENE), "--out",
                            str(out), "--duration", "1e-4"], cwd=REPO, capture_output=True)
    assert first.returncode == 0
    before = (out / "summary.json").read_text()
    proc = start(out, "--duration", "2.0", "--timestep", "1e-8")  # 2e8 steps: ~12 s
    _wait_until_running(proc, out)
    sent = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    proc.wait(10)
    # The loop returns to Python every CHUNK_STEPS steps (~0.15 s): 2 s covers the noise.
    assert time.perf_counter() - sent < 2.0
    assert proc.returncode == 130 and "interrupted" in proc.stderr.read()
    assert (out / "summary.json").read_text() == before  # the earlier complete set, unmixed
    assert json.loads(before)["steps"] == 4000  # 1e-4 s at the scene's 25 ns
    assert [p.name for p in tmp_path.iterdir()] == ["out"]  # no staging folder left behind


@pytest.mark.lammps
def test_killing_simulate_ends_lammps_too(tmp_path, start):
    proc = start(tmp_path / "out", "--engine", "lammps", "--duration", "0.5")  # 5e7 steps

    def running_lmp():
        return [c for c in psutil.Process(proc.pid).children(recursive=True) if "lmp" in c.name()]
    _until(running_lmp, proc, "lmp")
    lmp = running_lmp()
    proc.send_signal(signal.SIGTERM)
    proc.wait(15)
    gone, alive = psutil.wait_procs(lmp, timeout=10)
    assert not alive, f"lmp still running: {alive}"
    assert not (tmp_path / "out").exists() and list(tmp_path.iterdir()) == []
