"""Hard cases: a timestep sweep up to and past the guard, which warns and then refuses in one
line (the hard scenes in both engines are in tests/integration/test_hard_cases.py)."""

import json

import pytest

from analysis import cli
from analysis.measure import health
from tests.helpers import scene_data, write_scene


def simulate(scene, engine, out, *extra):
    code = cli.main(["simulate", str(scene), "--engine", engine, "--out", str(out), *extra])
    return code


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
