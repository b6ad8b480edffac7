"""A user's own scene, written outside the checkout, one command each: `run` (both engines,
compared and plotted, one summary), `plot` (of that folder, and of a one-engine `simulate`
folder), and a folder that is no run folder refused in one line."""

import json
import os
import subprocess
import sys

import pytest

from analysis import paths
from analysis.measure import auto_timestep, compare
from analysis.measure.accuracy import predicted_error
from analysis.model import chain
from analysis.paths import REPO
from analysis.pipeline import steps
from analysis.setup import scenes
from tests.helpers import scene_data, write_scene

pytestmark = [pytest.mark.lammps, pytest.mark.slow]

# Eight beads on a wall, a PTFE pair in the middle, 0.3 ms: the pulse reaches the wall at
# ~0.15 ms; predictable (its twin never departs).
MINE = scene_data(name="my_chain", chain=[{"material": "steel316", "count": 3},
                                          {"material": "ptfe", "count": 2},
                                          {"material": "steel316", "count": 3}],
                  wall={"material": "steel316"}, gravity=9.81, sensors={"top": 1, "soft": 4},
                  run={"duration": 3.0e-4, "timestep": 1.0e-8, "output_interval": 1.0e-6})
SUMMARY_KEYS = {"scene", "timestep_s", "steps", "duration_s", "wall_peak_N", "wall_peak_time_s",
                "agreement", "timestep", "warnings", "wall_clock_s", "provenance"}
FIGURES = ["forces.png", "space_time.png"]


def command(*args, cwd):
    """The command line as a user runs it, from their own folder (the checkout importable as
    an installed package would be)."""
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    return subprocess.run([sys.executable, "-m", "analysis", *map(str, args)], cwd=cwd, env=env,
                          capture_output=True, text=True)


def figures(folder) -> list[str]:
    found = sorted(p.name for p in paths.figures_in(folder).iterdir())
    assert all((paths.figures_in(folder) / f).stat().st_size > 10_000 for f in found)
    return found


def test_run_then_plot_a_scene_written_outside_the_checkout(tmp_path):
    home = tmp_path / "mine"
    home.mkdir()
    write_scene(home, MINE)
    done = command("run", "my_chain.yaml", "--out", "out", cwd=home)  # paths relative to home
    assert done.returncode == 0, done.stderr
    lines = done.stdout.strip().splitlines()
    assert 4 <= len(lines) <= 8 and lines[0].startswith("my_chain: the engines agree")
    out = home / "out"
    assert sorted(p.name for p in out.iterdir()) == [
        "comparison.json", "figures", "lammps", "reference", "summary.json"]
    assert figures(out) == FIGURES
    assert (out / "lammps/run/in.lammps").is_file() and (out / "lammps/run/log.lammps").is_file()
    assert not list(out.glob("lammps/run/*.dump"))
    runs = {e: json.loads(paths.summary_in(out / e).read_text()) for e in ("reference", "lammps")}
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary) == SUMMARY_KEYS
    assert summary["wall_peak_N"] == {e: runs[e]["wall_peak_N"] for e in runs}
    assert summary["wall_peak_time_s"] == {e: runs[e]["wall_peak_time_s"] for e in runs}
    assert summary["warnings"] == {e: runs[e]["warnings"] for e in runs}
    assert min(summary["wall_peak_N"].values()) > 1.0  # the pulse reached the wall
    agreement = summary["agreement"]
    assert agreement["wall_peak_agrees"] is True and agreement["chaotic"] is False
    assert agreement["over"] == "the whole run"
    assert agreement["wall_peak_relative_difference"] < compare.PEAK_TOLERANCE
    comparison = json.loads((out / "comparison.json").read_text())
    assert comparison["wall_peak_agrees"] is True and comparison["chaotic"] is False
    # the timestep's error: the accuracy study's error model at the scene's timestep
    model = chain.build(scenes.load(home / "my_chain.yaml"))
    expected = predicted_error(auto_timestep.error_model()["verlet"], 1e-8,
                               model.shortest_time_scale())
    assert summary["timestep"] == {"timestep_s": 1e-8, "auto": False,
                                   "predicted_wall_peak_rel_error": pytest.approx(expected)}

    # the reference folder is what simulate writes, to the bit
    done = command("simulate", "my_chain.yaml", "--out", "solo", cwd=home)
    assert done.returncode == 0, done.stderr
    solo = home / "solo"
    alone = json.loads(paths.summary_in(solo).read_text())
    assert set(alone) == set(runs["reference"])
    assert alone["wall_peak_N"] == runs["reference"]["wall_peak_N"]
    assert paths.signals_in(solo).read_bytes() == paths.signals_in(out / "reference").read_bytes()

    # plot, from another folder: the run's folder (both engines), the simulate folder (one)
    for folder in (out, solo):
        if paths.figures_in(folder).exists():
            for f in paths.figures_in(folder).iterdir():
                f.unlink()
        done = command("plot", folder, cwd=tmp_path)
        assert done.returncode == 0, done.stderr
        assert done.stdout.split() == [str(paths.figures_in(folder) / f) for f in FIGURES]
        assert figures(folder) == FIGURES

    # a folder that is no run folder: one line naming it and the fix, exit 2
    done = command("plot", home, cwd=tmp_path)  # a scene and run folders, but itself none
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.count("\n") == 1 and done.stderr.startswith(f"error: {home}: ")
    assert "; fix: " in done.stderr and "Traceback" not in done.stderr


def test_a_run_that_fails_leaves_no_folder(tmp_path, monkeypatch):
    """Staged: the figures fail after both engines have run and written their folders; the
    output folder is not there, nor its staging folder."""
    path = write_scene(tmp_path, MINE)

    def broken(*args, **kwargs):
        raise RuntimeError("drawing failed")

    monkeypatch.setattr(steps, "plot", broken)
    with pytest.raises(RuntimeError, match="drawing failed"):
        steps.run(path, tmp_path / "out", duration=5e-5)
    assert sorted(p.name for p in tmp_path.iterdir()) == [path.name]
