"""The claims as data: verdict rules on stub values and the measures on stub runs (measured
end to end in both engines in tests/integration/test_claims.py)."""

from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from analysis.paper import claims
from analysis.paper.claims import CLAIMS, Direction, Near
from analysis.paths import SCENES


@pytest.mark.parametrize("value,band", [(1.05, "agrees"), (0.91, "agrees"), (1.25, "close"),
                                        (0.75, "close"), (1.31, "differs"), (0.5, "differs")])
def test_near_bands(value, band):
    assert Near("numerical", paper="1 N")((value,)).startswith(f"{band} (")


def test_near_words_scale_and_note():
    verdict = Near("numerical", scale=100.0, note="calibrated", paper="~28%")((0.25,))
    assert verdict == "close (11 % below the paper's numerical ~28%); calibrated"


def test_a_near_verdict_takes_its_target_from_the_claims_paper_value_of_its_kind():
    claim = next(c for c in CLAIMS if c.key == "uniform_over_single")  # ~3x numerical, ~5x exp.
    assert claim.verdict.target == 3.0 and claim.verdict((3.0,)).endswith("numerical ~3x)")
    experimental = replace(claim, verdict=replace(claim.verdict, kind="experimental")).verdict
    assert experimental.target == 5.0
    assert experimental((5.5,)) == "agrees (10 % above the paper's experimental ~5x)"
    with pytest.raises(ValueError, match="uniform_wall.*experimental"):
        replace(CLAIMS[0], verdict=replace(CLAIMS[0].verdict, kind="experimental"))


def test_direction():
    rule = Direction(lambda v: v[0] > v[1], "more", "not more")
    assert rule((2, 1)) == "agrees: more" and rule((1, 2)) == "does not agree: not more"


def test_every_claim_names_existing_scenes_once():
    keys = [c.key for c in CLAIMS]
    assert len(keys) == len(set(keys))
    for claim in CLAIMS:
        assert len(claim.scenes) == len(set(claim.scenes)), claim.key
        for scene in claim.scenes:
            assert (SCENES / f"{scene}.yaml").exists(), (claim.key, scene)


class StubRuns:
    """A run source whose every signal is one pulse of a given height per scene."""

    def __init__(self, heights: dict[str, dict[str, float]], model):
        self.heights, self._model = heights, model

    def model(self, scene):
        return self._model

    def trajectory(self, scene, engine):
        """Only what the wall peak reads: the wall force, and its maximum (here at a sample)."""
        wall = self.signals(scene, engine)
        i = int(wall["wall_N"].idxmax())
        return SimpleNamespace(wall_force_N=wall["wall_N"].to_numpy(),
                               wall_force_max_N=float(wall["wall_N"][i]),
                               wall_force_max_time_s=float(wall["time_s"][i]))

    def signals(self, scene, engine):
        t = np.linspace(0.0, 1e-3, 1001)
        wall = 1.0 + self.heights[scene][engine] * np.exp(-(((t - 5e-4) / 2e-5) ** 2))
        return pd.DataFrame({"time_s": t, "wall_N": wall})


def test_evaluate_on_stub_runs_gives_rows_with_both_engines_and_the_chaos_note(make_model):
    scenes = ("alternating_shock", "double_container_shock")
    runs = StubRuns({"alternating_shock": {"reference": 18.0, "lammps": 18.0},
                     "double_container_shock": {"reference": 35.0, "lammps": 10.0}}, make_model())
    rows = claims.evaluate(runs, set(scenes), horizons={"double_container_shock": 2.5e-3})
    assert [r["key"] for r in rows] == ["alternating_worse"]  # the only claim on these scenes
    row = rows[0]
    assert row["values"]["reference"] == pytest.approx([18.0, 35.0], rel=1e-9)
    assert row["verdict"] == ("agrees: higher wall peak in the alternating chain (reference: "
                              "does not agree: the alternating chain gives the lower wall peak)"
                              "; chaotic: double_container_shock after 2.50 ms")


def test_claims_without_their_scenes_are_left_out(make_model):
    assert claims.evaluate(StubRuns({}, make_model()), set()) == []
