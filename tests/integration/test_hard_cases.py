"""Hard cases stay numerically stable in both engines.

Each scene of inputs/scenes/hard/ runs through `simulate` in the reference and in LAMMPS
(short runs): it finishes, the health check finds no NaN and no body passing another, the
energy drift stays under health.ENERGY_BOUND, an overlap past Hertz's small-strain range is
warned about, and both engines agree up to the predictability horizon (the timestep guard
that refuses a run is in tests/unit/test_hard_cases.py)."""

import json

import numpy as np
import pandas as pd
import pytest

from analysis.measure import health
from analysis.model import limits
from analysis.paths import SCENES
from tests.unit.test_hard_cases import simulate

HARD = sorted((SCENES / "hard").glob("*.yaml"))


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
