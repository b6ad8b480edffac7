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


def _wait_until_running(proc, seconds):
    time.sleep(seconds)
    assert proc.poll() is None, proc.stderr.read()


def test_ctrl_c_stops_a_long_reference_run_and_keeps_the_earlier_output(tmp_path, start):
    out = tmp_path / "out"
    first = subprocess.run([sys.executable, "-m", "analysis", "simulate", str(SCENE), "--out",
                            str(out), "--duration", "1e-4"], cwd=REPO, capture_output=True)
    assert first.returncode == 0
    before = (out / "summary.json").read_text()
    proc = start(out, "--duration", "2.0", "--timestep", "1e-8")  # 2e8 steps: ~12 s
    _wait_until_running(proc, 3.0)
    sent = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    proc.wait(10)
    # The loop returns to Python every CHUNK_STEPS steps (~0.15 s): 2 s covers start-up noise.
    assert time.perf_counter() - sent < 2.0
    assert proc.returncode == 130 and "interrupted" in proc.stderr.read()
    assert (out / "summary.json").read_text() == before  # the earlier complete set, unmixed
    assert json.loads(before)["steps"] == 4000  # 1e-4 s at the scene's 25 ns
    assert [p.name for p in tmp_path.iterdir()] == ["out"]  # no staging folder left behind


@pytest.mark.lammps
def test_killing_simulate_ends_lammps_too(tmp_path, start):
    proc = start(tmp_path / "out", "--engine", "lammps", "--duration", "0.5")  # 5e7 steps
    deadline = time.time() + 30
    lmp = []
    while time.time() < deadline and not lmp:
        lmp = [c for c in psutil.Process(proc.pid).children(recursive=True)
               if "lmp" in c.name()]
        time.sleep(0.2)
    assert lmp, "lmp never started"
    proc.send_signal(signal.SIGTERM)
    proc.wait(15)
    gone, alive = psutil.wait_procs(lmp, timeout=10)
    assert not alive, f"lmp still running: {alive}"
    assert not (tmp_path / "out").exists() and list(tmp_path.iterdir()) == []
