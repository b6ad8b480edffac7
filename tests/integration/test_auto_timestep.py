"""--timestep auto on scenes the accuracy study has not seen: the chosen timestep gives the
wall peak within the tolerance of the converged answer (analysis.engines.adaptive), and it
is within 4x of the largest timestep that would have met it (4x the choice misses)."""

import json

import pytest

from analysis import runner
from analysis.engines import adaptive, reference
from analysis.measure import observables
from analysis.model import chain
from analysis.pipeline import steps
from analysis.setup import scenes
from tests.helpers import scene_data, write_scene

TOLERANCE = 1e-4  # simulate's default wall-peak tolerance

UNSEEN = {
    # a triple container of the paper's beads (not an arrangement of the study)
    "triple": scene_data(
        name="triple", chain=[{"material": m, "count": c} for m, c in (
            ("steel316", 6), ("ptfe", 3), ("steel316", 5), ("ptfe", 4), ("steel316", 5),
            ("ptfe", 3), ("steel316", 6))],
        striker={"material": "al2o3", "mass": 0.47e-3, "drop_height": 0.00399},
        wall={"material": "steel316"}, gravity=9.81, sensors={"top": 3, "bottom": 30},
        run={"duration": 1.0e-3, "timestep": 1.0e-8, "output_interval": 5.0e-7}),
    # a heavier, faster striker on a short steel chain, no gravity
    "heavy_striker": scene_data(
        name="heavy_striker", chain=[{"material": "steel316", "count": 12}],
        striker={"material": "steel316", "mass": 5.0e-3, "velocity": 0.5},
        wall={"material": "steel316"}, sensors={"top": 2, "bottom": 11},
        run={"duration": 4.0e-4, "timestep": 1.0e-8, "output_interval": 5.0e-7}),
    # a precompressed PTFE-steel stack (2 N on every PTFE bead)
    "precompressed": scene_data(
        name="precompressed", chain=[{"material": "steel316", "count": 4},
                                     {"material": "ptfe", "count": 6},
                                     {"material": "steel316", "count": 4}],
        striker={"material": "al2o3", "mass": 0.47e-3, "velocity": 0.3},
        wall={"material": "steel316"}, gravity=9.81,
        added_force={"beads": [5, 6, 7, 8, 9, 10], "force": 2.0},
        sensors={"top": 2, "soft": 7, "bottom": 13},
        run={"duration": 1.0e-3, "timestep": 1.0e-8, "output_interval": 5.0e-7}),
}


def _peak(scene) -> float:
    return observables.step_wall_peak(reference.simulate(chain.build(scene)))[0]


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(UNSEEN))
def test_auto_timestep_meets_the_tolerance_without_wasting_steps(tmp_path, name):
    path = write_scene(tmp_path, UNSEEN[name])
    summary = steps.simulate(path, "reference", tmp_path / "out", timestep=runner.AUTO,
                             tolerance=TOLERANCE)
    assert summary["verified"] and summary["tolerance"] == TOLERANCE
    assert summary["estimated_wall_peak_rel_error"] <= TOLERANCE
    assert json.loads((tmp_path / "out/summary.json").read_text())["timestep_s"] == \
        summary["timestep_s"]
    scene = scenes.load(path)
    # the converged answer: adaptive DOP853 at rtol 1e-12 (good to ~1e-10 on these peaks)
    exact = observables.step_wall_peak(adaptive.simulate(chain.build(scene), rtol=1e-12))[0]
    assert abs(summary["wall_peak_N"] - exact) / exact <= TOLERANCE
    # 4x the chosen timestep misses the tolerance, so the choice is within 4x of the largest
    # that meets it (sampled every step: the step wall peak does not depend on the interval)
    four = 4.0 * summary["timestep_s"]
    coarse = scene.with_run(timestep=four, output_interval=four,
                            duration=four * (scene.run.duration // four))
    assert abs(_peak(coarse) - exact) / exact > TOLERANCE
