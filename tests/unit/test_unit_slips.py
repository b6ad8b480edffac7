"""Unit slips that can still make sense to run are warned about, each as one line naming the
key, the value and the likely slip, in the summary's warnings and on stderr (those that make
running pointless are refused: tests/test_bad_input.py). The paper's own scenes carry none.
The timestep guard's advice never contradicts the settings, and the output estimate is close
to what a run writes."""

import json
import re

import numpy as np
import pytest

from analysis import cli, runner
from analysis.engines import cost, reference
from analysis.model import chain, limits
from analysis.paths import SCENES
from analysis.setup import plausibility, scenes
from tests.helpers import scene_data, write_scene

PAPER = sorted(SCENES.glob("*.yaml"))
WITH_WALL = [p for p in PAPER + sorted((SCENES / "hard").glob("*.yaml"))
             if scenes.load(p).wall is not None]
WALL = {"wall": {"material": "steel316"}, "gravity": 9.81}
SHORT = {"duration": 1.0e-5, "timestep": 1.0e-8, "output_interval": 1.0e-6}


@pytest.mark.parametrize("path", PAPER, ids=[p.stem for p in PAPER])
def test_the_paper_scenes_pass_every_slip_check(path):
    scene = scenes.load(path)  # refuses nothing
    assert plausibility.warnings(scene) == []
    for engine in ("reference", "lammps"):  # the output, memory, hours and timestep guards
        model = runner.checked_model(scene, engine)
    assert runner.arrival_warnings(model) == []


# (id, scene keys changed from tests.helpers.BASE, words of the warning: key and value, slip)
WARNED = [
    ("bead masses converted twice", {"chain": [{"material": "steel316", "count": 3,
                                                "mass": 0.45e-6}]},
     ("chain[0].mass: 4.5e-07 kg per bead", "1/1004 of steel316's 8000 kg/m^3",
      "likely a mass converted from g to kg twice (4.5e-07 for 0.00045)")),
    ("PTFE beads given the steel beads' mass",
     {"chain": [{"material": "steel316", "count": 2},
                {"material": "ptfe", "count": 1, "mass": 0.45e-3},
                {"material": "steel316", "count": 1},
                {"material": "ptfe", "count": 1, "mass": 0.45e-3}]},
     ("chain[1].mass: 0.00045 kg per bead (and 1 more section like it)",
      "3.62x ptfe's 2200 kg/m^3", "likely the material: it fits steel316")),
    ("striker mass in grams", {"striker": {"material": "al2o3", "mass": 0.47, "velocity": 0.3}},
     ("striker.mass: 0.47 kg", "outside a striker rod's plausible 0.1 to 1000",
      "likely a mass in g written as kg (0.47 for 0.00047)")),
    ("drop height in mm", {"striker": {"material": "al2o3", "mass": 0.47e-3, "drop_height": 3.99}},
     ("striker.drop_height: 3.99 m (an impact at 8.85 m/s)",
      "likely a length in mm written as m (3.99 for 0.00399)")),
    ("run too short for the pulse to reach the wall", {**WALL, "run": SHORT},
     ("run.duration: 1e-05 s ends before the striker's pulse reaches the wall",
      "likely an exponent off (1e-05 for 0.0001)")),
]


@pytest.mark.parametrize("changes,words", [c[1:] for c in WARNED], ids=[c[0] for c in WARNED])
def test_a_slip_that_can_make_sense_runs_with_one_warning_line(tmp_path, capsys, changes, words):
    path, out = write_scene(tmp_path, scene_data(**changes)), tmp_path / "out"
    assert cli.main(["simulate", str(path), "--out", str(out)]) == 0
    printed = [line for line in capsys.readouterr().err.splitlines()
               if line.startswith(f"warning: {path}: ") and words[0] in line]
    assert len(printed) == 1 and all(w in printed[0] for w in words), printed
    assert "; fix: " in printed[0]
    summary = json.loads((out / "summary.json").read_text())
    assert printed[0].removeprefix(f"warning: {path}: ") in summary["warnings"]


@pytest.mark.parametrize("path", WITH_WALL, ids=[p.stem for p in WITH_WALL])
def test_the_pulse_reaches_the_wall_no_earlier_than_estimated(path):
    """limits.wall_arrival_time errs early (the 63 g shocks, the precompressed chains and the
    1000:1 mass ratio included), so the warning never fires on a run whose pulse arrives; and
    by at most its docstring's 2.5x, so it still catches a run of a tenth of the time."""
    scene = scenes.load(path)
    model = chain.build(scene.with_run(duration=min(scene.run.duration, 1e-3)))
    traj = reference.simulate(model)
    rise = traj.wall_force_N - traj.wall_force_N[0]
    reached = traj.time_s[np.argmax(rise >= 0.5 * rise.max())]  # half its peak, first
    arrival = limits.wall_arrival_time(model)
    assert arrival <= reached <= 2.6 * arrival


def test_no_wall_or_no_pulse_is_nothing_to_reach(make_model):
    assert runner.arrival_warnings(make_model(run=SHORT)) == []  # tests.helpers.BASE: no wall
    at_rest = {"material": "al2o3", "mass": 0.47e-3, "velocity": 0.0}
    assert runner.arrival_warnings(make_model(**WALL, striker=at_rest, run=SHORT)) == []


# (id, scene keys changed from BASE, the key the refusal names)
TIMESTEPS = [
    ("too long for the masses, not for the beads", {
        "chain": [{"material": "steel316", "count": 3, "mass": 0.45e-6}],
        "run": {"duration": 1.0e-4, "timestep": 5.0e-8, "output_interval": 1.0e-6}},
     "chain[0].mass"),
    ("too long for the beads", {
        "run": {"duration": 1.0e-4, "timestep": 5.0e-6, "output_interval": 1.0e-5}},
     "run.timestep"),
]


@pytest.mark.parametrize("changes,key", [c[1:] for c in TIMESTEPS], ids=[c[0] for c in TIMESTEPS])
def test_the_timestep_advice_can_be_followed(tmp_path, capsys, changes, key):
    """The advised timestep is shorter than the refused one, divides the output interval and
    runs; where only the masses make the timestep too long, the refusal names them."""
    path = write_scene(tmp_path, scene_data(**changes))
    assert cli.main(["simulate", str(path), "--out", str(tmp_path / "refused")]) == 2
    line = capsys.readouterr().err.strip()
    assert f": {key}: timestep " in line, line
    advised = re.search(r"use --timestep (\S+) or smaller", line).group(1)
    assert float(advised) < changes["run"]["timestep"]
    assert cli.main(["simulate", str(path), "--out", str(tmp_path / "out"),
                     "--timestep", advised]) == 0


@pytest.mark.parametrize("name", ["double_container_precompressed_solitary",
                                  "uniform_steel_solitary", "uniform_steel_shock"])
def test_the_output_estimate_is_what_a_run_writes_within_a_factor_of_2(tmp_path, name):
    path, out = SCENES / f"{name}.yaml", tmp_path / "out"
    assert cli.main(["simulate", str(path), "--out", str(out), "--duration", "5e-4"]) == 0
    written = sum(f.stat().st_size for f in out.rglob("*") if f.is_file())
    estimate = cost.output_bytes(scenes.load(path).with_run(duration=5e-4), "reference")
    assert 0.9 * written <= estimate <= 2.0 * written


def test_max_output_gb_sets_the_output_limit(tmp_path, capsys):
    args = ["simulate", str(SCENES / "uniform_steel_solitary.yaml"), "--duration", "2e-4"]
    # about 0.3 MB: over 1e-5 GB, under 1e-3 GB
    assert cli.main([*args, "--out", str(tmp_path / "a"), "--max-output-gb", "1e-5"]) == 2
    assert "--max-output-gb" in capsys.readouterr().err and not (tmp_path / "a").exists()
    assert cli.main([*args, "--out", str(tmp_path / "b"), "--max-output-gb", "1e-3"]) == 0
