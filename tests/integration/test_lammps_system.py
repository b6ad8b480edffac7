"""The user's own LAMMPS, for real: Debian's (apt's lammps, 29 Sep 2021 stable on bookworm)
runs every paper scene through `simulate --engine lammps` with GRANULAR_CONTAINERS_LMP naming
its lmp, and its wall peaks match the wheel's lmp (22 Jul 2025) to 1e-9 (a chaotic scene's up
to its predictability horizon, to the 1e-6 round-off grows to there), the provenance naming
the LAMMPS that ran; an `mpirun -np 2 lmp` line of Debian's Open MPI, its driver killed, leaves
no process behind. Marker lammps_system: `make test-lammps-system` installs apt's lammps
(root) and runs these (CI does); DEBIAN_LMP names its lmp (default /usr/bin/lmp)."""

import json
import os
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pandas as pd
import psutil
import pytest
import yaml

from analysis import paths
from analysis.measure import compare
from analysis.paths import REPO
from tests.helpers import runs_lammps_input

pytestmark = [pytest.mark.lammps_system, pytest.mark.lammps, pytest.mark.slow]

DEBIAN_LMP = os.environ.get("DEBIAN_LMP", "/usr/bin/lmp")
# 1e-9 relative, on the wall peak over every step of a scene that is not chaotic (its
# predictability horizon is its whole run): both LAMMPS run the same rendered input (but for
# the syntax of their versions: the same reduction), with the same double-precision velocity
# Verlet, Hertz law and running wall maximum. What differs is the compiler, its flags (fused
# multiply-adds, the order of a few sums) and the LAMMPS version around the same formulas:
# round-off, ~1e-16 a step, which a solitary wave carries unchanged (measured 1.7e-16 to
# 3.6e-16) and a 63 g striker's shock amplifies (3.6e-12 uniform steel, 2.6e-11 alternating,
# over 1e6 and 8e5 steps). 1e-9 leaves that 40x and stays 400x below the smallest physical
# difference the project resolves (a wall peak's timestep error, ~4e-7), while a wrong
# modulus, a missing effect or a skipped step moves a wall peak by 1e-4 or more.
PEAK_RTOL = 1e-9
# A chaotic scene's peak over its whole run can come after its horizon, where round-off has
# grown to percent (measured 7.8e-2 on the precompressed double container's): like the
# cross-code check (analysis.measure.compare.agreement), such a scene is compared on its
# sampled wall peak up to the horizon. There a 1e-12 change of the striker's speed
# (PERTURBATION) has grown to at most DEPARTURE of the peak, so round-off of ~1e-15 (a few
# ulps) grows to at most DEPARTURE * 1e-15 / PERTURBATION = 1e-6 (measured 2e-12 to 3.5e-9).
ROUND_OFF = 1e-15
CHAOTIC_RTOL = compare.DEPARTURE * ROUND_OFF / compare.PERTURBATION
WORKERS = 2  # simulate processes at a time (the machine's cores)


def paper_scenes() -> list[str]:
    """The scenes the pipeline runs: inputs/pipeline.yaml's scenes ('all': every
    inputs/scenes/*.yaml, as the Snakefile reads it)."""
    chosen = yaml.safe_load((REPO / "inputs/pipeline.yaml").read_text())["scenes"]
    every = sorted(p.stem for p in (REPO / "inputs/scenes").glob("*.yaml"))
    return every if chosen == "all" else list(chosen)


def simulate(scene: str, out: Path, lmp: str | None) -> tuple[dict, float]:
    """`simulate --engine lammps` of a paper scene, GRANULAR_CONTAINERS_LMP=lmp (None: unset,
    the wheel's lmp): its summary and the seconds it took."""
    env = {k: v for k, v in os.environ.items() if k != paths.LMP_VARIABLE}
    if lmp is not None:
        env[paths.LMP_VARIABLE] = lmp
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "analysis", "simulate",
                           str(paths.scene_file(scene)), "--engine", "lammps", "--out", str(out)],
                          cwd=REPO, env=env, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, f"{scene} ({lmp or 'wheel'}): {done.stderr[-2000:]}"
    return json.loads(paths.summary_in(out).read_text()), time.perf_counter() - start


@pytest.fixture(scope="module")
def debian_lmp():
    if not os.access(DEBIAN_LMP, os.X_OK):
        pytest.fail(f"{DEBIAN_LMP} is missing: `make test-lammps-system` installs apt's lammps",
                    pytrace=False)
    return DEBIAN_LMP


@pytest.fixture(scope="module")
def runs(debian_lmp, tmp_path_factory):
    """Every paper scene in both LAMMPS, WORKERS at a time: {scene: {lmp: summary}}."""
    root = tmp_path_factory.mktemp("lammps_system")
    jobs = [(s, name, lmp) for s in paper_scenes() for name, lmp in
            (("debian", debian_lmp), ("wheel", None))]
    start = time.perf_counter()
    with ThreadPoolExecutor(WORKERS) as pool:
        done = list(pool.map(lambda job: simulate(job[0], root / job[0] / job[1], job[2]), jobs))
    print(f"{len(jobs)} simulate runs in {time.perf_counter() - start:.1f} s")
    found: dict = {}
    for (scene, name, _), (summary, seconds) in zip(jobs, done, strict=True):
        found.setdefault(scene, {}).update({name: summary, f"{name}_folder": root / scene / name})
        print(f"  {scene} {name}: {seconds:.1f} s")
    return found




@pytest.mark.parametrize("scene", paper_scenes())
def test_debian_lammps_gives_the_wheels_wall_peak(runs, scene):
    debian, wheel = runs[scene]["debian"], runs[scene]["wheel"]
    assert debian["steps"] == wheel["steps"]
    horizon = wheel["predictability_horizon_s"]  # the reference twin's: the same for both
    every = abs(debian["wall_peak_N"] - wheel["wall_peak_N"]) / abs(wheel["wall_peak_N"])
    tables = [pd.read_csv(paths.signals_in(runs[scene][f"{n}_folder"])) for n in ("debian", "wheel")]
    peaks = [compare.wall_peak_until(table, horizon) for table in tables]  # the cross-code check's
    early = abs(peaks[0] - peaks[1]) / abs(peaks[1])
    chaotic = horizon < tables[1]["time_s"].iloc[-1]  # as compare.compare says it
    print(f"{scene}: wall peak {wheel['wall_peak_N']!r} N (wheel), relative difference "
          f"{every:.3g} over the run, {early:.3g} sampled up to the horizon "
          f"({horizon * 1e3:.4g} ms{', chaotic' if chaotic else ''})")
    if chaotic:
        assert early <= CHAOTIC_RTOL
    else:
        assert every <= PEAK_RTOL


def test_the_provenance_names_the_lammps_that_ran(runs, debian_lmp):
    scene = paper_scenes()[0]
    debian = runs[scene]["debian"]["provenance"]["lammps"]
    wheel = runs[scene]["wheel"]["provenance"]["lammps"]
    assert debian["source"] == "env" and debian["command"] == debian_lmp
    assert debian["path"] == os.path.realpath(debian_lmp)
    assert debian["version"].startswith("29 Sep 2021")  # bookworm's stable release
    assert wheel["source"] == "default" and wheel["version"].startswith("22 Jul 2025")


def _descendants(pid: int) -> list[psutil.Process]:
    try:
        return psutil.Process(pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []


@pytest.mark.parametrize("ranks", [1, 2])
def test_sigkill_of_simulate_ends_the_users_lammps_and_its_helpers(debian_lmp, tmp_path, ranks):
    """The user's command, its driver killed with SIGKILL: Debian's lmp alone (an Open MPI
    singleton, which starts an orted of its own) ends by the parent-death signal and its
    orted with it; `mpirun -np 2 lmp`: mpirun ends by that signal and takes its ranks down."""
    root = ["--allow-run-as-root"] if os.geteuid() == 0 else []  # Open MPI refuses root else
    line = debian_lmp if ranks == 1 else " ".join(["mpirun", *root, "-np", "2", debian_lmp])
    proc = subprocess.Popen([sys.executable, "-m", "analysis", "simulate",
                             str(paths.scene_file("uniform_steel_solitary")), "--engine", "lammps",
                             "--duration", "0.5", "--max-output-gb", "8", "--lmp", line,
                             "--out", str(tmp_path / "out")], cwd=REPO, stderr=subprocess.PIPE,
                            text=True)
    started: list[psutil.Process] = []
    try:
        deadline, running = time.time() + 60, []
        while time.time() < deadline and len(running) < ranks:
            running = [p for p in _descendants(proc.pid) if runs_lammps_input(p, debian_lmp)]
            time.sleep(0.2)
        assert len(running) == ranks, f"lmp never ran: {proc.poll()} {_descendants(proc.pid)}"
        time.sleep(1.0)  # past MPI_Init, into the run
        started = _descendants(proc.pid)  # lmp or mpirun, the ranks, any helper (orted)
        names = sorted(p.name() for p in started)
        sent = time.perf_counter()
        proc.send_signal(signal.SIGKILL)
        proc.wait(5)
        # 10 s: the kernel ends lmp or mpirun at once; the ranks and orted end when they do
        gone, alive = psutil.wait_procs(started, timeout=10)
        assert not alive, f"still running {time.perf_counter() - sent:.1f} s after SIGKILL: {alive}"
        print(f"{names} gone {time.perf_counter() - sent:.2f} s after SIGKILL")
    finally:  # a failed test must not leave a 5e7-step run loading the machine
        for p in [*started, *_descendants(proc.pid)]:
            try:
                p.kill()
            except psutil.NoSuchProcess:
                pass
        proc.kill()
        proc.wait()
