"""The Python API's simulate with --timestep auto: the timestep chosen and verified on the
scene, and the Run's summary as the command line's (its wall peak over every step)."""

import pytest

from analysis import api, runner
from analysis.measure import observables
from tests.helpers import scene_data, write_scene

TOLERANCE = 1e-4

# Eight beads on a wall, a PTFE pair in the middle: the pulse reaches the wall at ~0.15 ms,
# so the wall peak is there to check the timestep on.
SMALL = scene_data(chain=[{"material": "steel316", "count": 3}, {"material": "ptfe", "count": 2},
                          {"material": "steel316", "count": 3}],
                   wall={"material": "steel316"}, gravity=9.81, sensors={"top": 1, "soft": 4},
                   run={"duration": 3.0e-4, "timestep": 1.0e-8, "output_interval": 1.0e-6})


def test_api_simulate_chooses_and_verifies_the_timestep(tmp_path):
    path = write_scene(tmp_path, SMALL)
    run = api.simulate(path, timestep=runner.AUTO, tolerance=TOLERANCE)
    summary = run.summary
    # the choice: verified on the scene by runs at half of it, within the tolerance
    assert summary["verified"] is True and summary["tolerance"] == TOLERANCE
    assert summary["estimated_wall_peak_rel_error"] <= TOLERANCE
    assert summary["predicted_wall_peak_rel_error"] > 0
    # the run was made at the chosen timestep, a whole fraction of the output interval
    dt = summary["timestep_s"]
    assert run.model.scene.run.timestep == dt == run.trajectory.timestep_s
    assert SMALL["run"]["output_interval"] / dt == pytest.approx(
        round(SMALL["run"]["output_interval"] / dt), rel=1e-9)
    # the summary's wall peak is the trajectory's, over every step
    peak, when = observables.step_wall_peak(run.trajectory)
    assert peak > 0 and summary["wall_peak_N"] == peak and summary["wall_peak_time_s"] == when
    # a verified timestep needs no rule-of-thumb warning; the Run's warnings are its summary's
    assert run.warnings == summary["warnings"] == []
