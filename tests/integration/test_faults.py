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
from tests.helpers import runs_lammps_input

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
    proc = start(out, "--duration", "2.0", "--timestep", "1e-8",  # 2e8 steps: ~12 s
                 "--max-output-gb", "4")  # 3.4 GB estimated: allowed, the run is stopped first
    _wait_until_running(proc, out)
    sent = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    proc.wait(10)
    stopped = time.perf_counter() - sent
    print(f"stopped {stopped:.3f} s after SIGINT")
    # The loop returns to Python about every CHUNK_S (0.1 s) of wall time, the staged folder
    # is removed and the process exits without the interpreter's teardown (__main__):
    # measured 0.03-0.12 s; 1 s leaves the rest to a loaded 2-core machine.
    assert stopped < 1.0
    assert proc.returncode == 130 and "interrupted" in proc.stderr.read()
    assert (out / "summary.json").read_text() == before  # the earlier complete set, unmixed
    assert json.loads(before)["steps"] == 4000  # 1e-4 s at the scene's 25 ns
    assert [p.name for p in tmp_path.iterdir()] == ["out"]  # no staging folder left behind


def _long_lammps_run(start, out):
    """A started long LAMMPS simulate, and its lmp processes once they run."""
    proc = start(out, "--engine", "lammps", "--duration", "0.5",  # 5e7 steps
                 "--max-output-gb", "8")  # 4.7 GB estimated (dumps): allowed, lmp is killed first

    def running_lmp():
        return [c for c in psutil.Process(proc.pid).children(recursive=True)
                if runs_lammps_input(c)]
    _until(running_lmp, proc, "lmp")
    return proc, running_lmp()


@pytest.mark.lammps
def test_killing_simulate_ends_lammps_too(tmp_path, start):
    proc, lmp = _long_lammps_run(start, tmp_path / "out")
    proc.send_signal(signal.SIGTERM)
    proc.wait(15)
    gone, alive = psutil.wait_procs(lmp, timeout=10)
    assert not alive, f"lmp still running: {alive}"
    assert not (tmp_path / "out").exists() and list(tmp_path.iterdir()) == []


@pytest.mark.lammps
def test_sigkill_of_simulate_ends_lammps_too(tmp_path, start):
    """No handler runs on SIGKILL: lmp ends by its parent-death signal (engines/lammps/run.py)."""
    proc, lmp = _long_lammps_run(start, tmp_path / "out")
    sent = time.perf_counter()
    proc.kill()
    proc.wait(5)
    gone, alive = psutil.wait_procs(lmp, timeout=5)
    # The kernel kills lmp as the driver exits (measured 0.06 s to a zombie, ~2 s until it is
    # reaped and wait_procs sees it gone): 5 s covers a loaded machine.
    assert not alive, f"lmp still running {time.perf_counter() - sent:.1f} s after SIGKILL: {alive}"
    print(f"lmp gone {time.perf_counter() - sent:.3f} s after SIGKILL")
