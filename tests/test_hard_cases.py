"""Tier 5: hard cases stay numerically stable in both engines, or are refused.

Each scene of inputs/scenes/hard/ runs through `simulate` in the reference and in LAMMPS
(short runs): it finishes, the health check finds no NaN and no body passing another, the
energy drift stays under health.ENERGY_BOUND, an overlap past Hertz's small-strain range is
warned about, and both engines agree up to the predictability horizon."""

import json

import numpy as np
import pandas as pd
import pytest

from analysis import cli
from analysis.measure import health
from analysis.model import limits
from analysis.paths import SCENES
from tests.helpers import scene_data, write_scene

HARD = sorted((SCENES / "hard").glob("*.yaml"))


def simulate(scene, engine, out, *extra):
    code = cli.main(["simulate", str(scene), "--engine", engine, "--out", str(out), *extra])
    return code


@pytest.mark.lammps
@pytest.mark.slow
@pytest.mark.parametrize("scene", HARD, ids=[p.stem for p in HARD])
def test_hard_case_is_stable_and_both_engines_agree(scene, tmp_path, capsys):
    summaries, tables = {}, {}
    for engine in ("reference", "lammps"):
        assert simulate(scene, engine, tmp_path / engine) == 0, capsys.readouterr().err
        summaries[engine] = json.loads((tmp_path / engine / "summary.json").read_text())
        tables[engine] = pd.read_csv(tmp_path / engine / "signals.csv")
    for summary in summaries.values():
        assert summary["energy_drift"] < health.ENERGY_BOUND
        beyond_hertz = summary["largest_overlap_ratio"] > limits.HERTZ_OVERLAP_LIMIT
        assert beyond_hertz == any("small-strain range" in w for w in summary["warnings"])
    horizon = summaries["reference"]["predictability_horizon_s"]
    # Up to half the horizon: the twin's one-time 1e-12 change of the striker's speed, grown
    # exponentially to 1e-3 of a peak at the horizon, is there still ~sqrt(1e-12 * 1e-3)
    # ~ 3e-8. Round-off between the codes, injected at every step, grows as fast and can
    # reach 1e-3 a little before the twin (the 20 ms precompressed case: at 4.4 ms against the
    # horizon's 4.7 ms), but at half the horizon it is ~1e-7: 1e-5 of the largest force leaves
    # margin and still fails any modelling difference (>= 1e-3 from the start).
    early = tables["reference"]["time_s"] <= 0.5 * horizon
    columns = [c for c in tables["reference"].columns if c.endswith("_N")]
    ref = tables["reference"].loc[early, columns].to_numpy()
    lmp = tables["lammps"].loc[early, columns].to_numpy()
    assert np.abs(lmp - ref).max() <= 1e-5 * np.abs(ref).max()


def _sweep_scene(tmp_path):
    """The double container with a 10 us output interval, so every swept dt divides it."""
    data = scene_data(
        name="sweep", chain=[{"material": "steel316", "count": 8}, {"material": "ptfe", "count": 5},
                             {"material": "steel316", "count": 6}, {"material": "ptfe", "count": 5},
                             {"material": "steel316", "count": 8}],
        striker={"material": "al2o3", "mass": 0.47e-3, "drop_height": 0.00399},
        wall={"material": "steel316"}, gravity=9.81, sensors={"top": 4, "bottom": 29},
        run={"duration": 1.0e-3, "timestep": 1.0e-8, "output_interval": 1.0e-5})
    return write_scene(tmp_path, data)


@pytest.mark.parametrize("dt,outcome", [(1e-8, "ok"), (1e-7, "ok"), (5e-7, "warning"),
                                        (1e-6, "warning"), (2e-6, "refused"), (5e-6, "refused"),
                                        (1e-5, "refused")])
def test_timestep_sweep_up_to_and_past_the_guard(tmp_path, capsys, dt, outcome):
    """The guard's accurate limit for this chain is 1.21e-6 s and its stable limit 4.84e-6 s
    (at 1e-5 s the unguarded run gives NaN, at 5e-6 s a wall peak 7 % off)."""
    scene = _sweep_scene(tmp_path)
    code = simulate(scene, "reference", tmp_path / "out", "--timestep", str(dt))
    err = capsys.readouterr().err
    if outcome == "refused":
        assert code == 2 and "--timestep" in err and "use --timestep" in err
        assert len(err.strip().splitlines()) == 1
        assert not (tmp_path / "out").exists()
    else:
        assert code == 0, err
        summary = json.loads((tmp_path / "out/summary.json").read_text())
        assert summary["energy_drift"] < health.ENERGY_BOUND
        assert any("steps per shortest contact time" in w
                   for w in summary["warnings"]) == (outcome == "warning")
