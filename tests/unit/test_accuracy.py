"""The accuracy study's measurements on inputs with known answers: the timestep ladder,
observed orders of exact power laws, Richardson extrapolation, the error model and the
choice of a timestep from it, and which runs count as reaching a target."""

import math
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from analysis.measure import accuracy, auto_timestep
from analysis.model import chain, limits
from analysis.setup import scenes
from tests.helpers import scene_data, write_scene


def test_ladder_is_1_2_5_from_smallest_to_largest():
    assert accuracy.ladder(1e-9, 2e-5) == [1e-9, 2e-9, 5e-9, 1e-8, 2e-8, 5e-8, 1e-7, 2e-7, 5e-7,
                                           1e-6, 2e-6, 5e-6, 1e-5, 2e-5]
    assert accuracy.ladder(2e-9, 4e-9) == [2e-9]


@pytest.mark.parametrize("order", [1.0, 2.0, 4.0])
def test_observed_order_of_an_exact_power_law(order):
    dt = np.array(accuracy.ladder(1e-9, 1e-6))
    err = 3.0 * (dt / 1e-6) ** order * 1e-3
    # exact power law: the slope is recovered to round-off (1e-9 absolute on the exponent)
    assert accuracy.observed_order(dt, err) == pytest.approx(order, abs=1e-9)


def test_observed_order_ignores_round_off_floor_and_broken_points():
    dt = np.array(accuracy.ladder(1e-9, 1e-5))
    err = (dt / 1e-6) ** 2 * 1e-4
    err[:3] = [5e-8, 3e-8, 2e-8]  # round-off: the error grows again as the step shrinks
    err[-1] = math.nan            # a broken-down run
    assert accuracy.observed_order(dt, err) == pytest.approx(2.0, abs=1e-9)  # exact power law
    assert math.isnan(accuracy.observed_order(dt[:2], err[:2]))  # too few points to fit


def test_richardson_removes_the_leading_error_term():
    exact, c = 2.5, 0.7
    value = lambda h: exact + c * h**2  # noqa: E731  a second-order method's answer
    # exact for an h^2 error, but for round-off
    assert accuracy.richardson(value(1e-3), value(5e-4)) == pytest.approx(exact, rel=1e-14)


def _sweep(constant: float, order: float, time_scale: float, scene="s") -> pd.DataFrame:
    dt = np.array(accuracy.ladder(1e-9, 1e-6))
    err = constant * (dt / time_scale) ** order
    return pd.DataFrame({"scene": scene, "engine": "reference", "integrator": "verlet",
                         "timestep_s": dt, "time_scale_s": time_scale,
                         "wall_peak_rel_error": err, "status": "ok", "sweep": "timestep",
                         "chaotic": False})


def test_error_model_fit_and_timestep_choice_invert_each_other():
    chaotic = _sweep(1e3, 2.0, 1e-5, "c").assign(chaotic=True)  # left out of the fit
    rows = pd.concat([_sweep(0.5, 2.0, 1e-5, "a"), _sweep(2.0, 2.0, 2e-5, "b"), chaotic])
    fit = accuracy.fit_error_model(rows)["verlet"]
    assert fit["order"] == pytest.approx(2.0, abs=1e-9)  # exact power laws: a least-squares fit
    assert fit["constant"] == pytest.approx(2.0, rel=1e-9)  # the larger C (safe side), to the fit's p
    dt = accuracy.timestep_for(fit, 1e-6, 1e-5)
    assert accuracy.predicted_error(fit, dt, 1e-5) == pytest.approx(1e-6, rel=1e-12)  # inverses


def test_recommended_timestep_divides_the_output_interval_and_meets_the_model(tmp_path):
    model = chain.build(scenes.load(write_scene(tmp_path, scene_data(wall={"material":
                                                                           "steel316"}))))
    fits = {"verlet": {"order": 2.0, "constant": 1.0}}
    dt, predicted = auto_timestep.recommended_timestep(model, 1e-4, "verlet", fits)
    ratio = model.scene.run.output_interval / dt
    assert abs(ratio - round(ratio)) < 1e-9  # a whole number of steps per sample
    assert predicted <= 1e-4 and dt <= limits.accurate_timestep(model)
    # the next whole fraction of the interval up would miss the tolerance or the guard
    longer = model.scene.run.output_interval / (round(ratio) - 1)
    assert (accuracy.predicted_error(fits["verlet"], longer, model.shortest_time_scale()) > 1e-4
            or longer > limits.accurate_timestep(model))


def test_a_run_past_a_miss_does_not_count_as_reaching_the_target():
    rows = pd.DataFrame({"sweep": "timestep", "timestep_s": [1e-9, 2e-9, 5e-9, 1e-8],
                         "wall_peak_rel_error": [1e-8, 2e-6, 1e-7, 5e-5],  # 5e-9 by luck
                         "status": "ok", "wall_clock_s": [4.0, 2.0, 1.0, 0.5]})
    assert list(accuracy.reliable_runs(rows, 1e-6)["timestep_s"]) == [1e-9]


def test_signals_only_gives_the_same_signals_with_memory_that_follows_the_output(
        tmp_path, monkeypatch):
    """--signals-only reduces each chunk to its signals as it goes: the table and summary are
    those of the full run, exactly, and the memory estimate no longer grows with N x samples."""
    from analysis.engines import cost, reference
    from analysis.pipeline import steps
    monkeypatch.setattr(reference, "CHUNK_VALUES", 4 * 3 * 25)  # 4 bodies: 25-sample chunks
    path = write_scene(tmp_path, scene_data(wall={"material": "steel316"}, gravity=9.81))
    full = steps.simulate(path, "reference", tmp_path / "full")
    lean = steps.simulate(path, "reference", tmp_path / "lean", signals_only=True)
    differ = ("wall_clock_s", "trajectory_kept", "provenance")  # timing, mode, date
    assert {k: v for k, v in full.items() if k not in differ} == \
        {k: v for k, v in lean.items() if k not in differ}
    assert (tmp_path / "full/signals.csv").read_text() == (tmp_path / "lean/signals.csv").read_text()
    assert not (tmp_path / "lean/trajectory.h5md").exists()
    long = scenes.load(path)  # 100 000 beads, 2 ms sampled every 0.5 us: 4001 samples
    long = replace(long, chain=(replace(long.chain[0], count=100_000),),
                   run=replace(long.run, duration=2e-3, output_interval=5e-7))
    kept = cost.memory_bytes(long, "reference")
    reduced = cost.memory_bytes(long, "reference", keep_trajectory=False)
    assert kept > 30e9 and reduced < 0.5e9  # 4001 x 3e5 values held ~4 times; a 64 MB chunk


def test_auto_timestep_refuses_a_scene_without_a_wall_in_one_line(tmp_path):
    from analysis.errors import InputError
    model = chain.build(scenes.load(write_scene(tmp_path, scene_data())))
    with pytest.raises(InputError, match="no wall"):
        auto_timestep.recommended_timestep(model, 1e-4, "verlet",
                                           {"verlet": {"order": 2.0, "constant": 1.0}})


def _wall_scene(tmp_path, **run):
    data = scene_data(wall={"material": "steel316"}, gravity=9.81,
                      run={"duration": 2e-4, "timestep": 1e-8, "output_interval": 1e-6, **run})
    return chain.build(scenes.load(write_scene(tmp_path, data)))


def test_a_run_has_no_error_against_itself(tmp_path):
    from analysis.engines import reference
    from analysis.measure import observables
    model = _wall_scene(tmp_path)
    traj = reference.simulate(model)
    table = observables.signals(model, traj)
    errors = accuracy.run_errors(model, traj, table, traj, table, grid=1e-6)
    assert errors["wall_peak_rel_error"] == 0 and errors["wall_peak_time_error_s"] == 0
    assert errors["signals_rel_l2"] == 0 and errors["sampled_wall_peak_N"] > 0
    assert errors["energy_rel_error"] < 1e-6  # the run's own drift at 10 ns (about 1e-8 here)


def test_errors_against_the_converged_answer_fall_at_second_order(tmp_path):
    """Velocity Verlet at 20 and 10 ns against adaptive DOP853: the signals error falls 4x
    (3 to 5: the contact onsets make the error constant vary a little with the step)."""
    from analysis.engines import adaptive, reference
    from analysis.measure import observables
    model = _wall_scene(tmp_path)
    exact = adaptive.simulate(model, rtol=1e-12)
    exact_table = observables.signals(model, exact)
    found = []
    for dt in (2e-8, 1e-8):
        m = chain.build(model.scene.with_run(timestep=dt))
        traj = reference.simulate(m)
        found.append(accuracy.run_errors(m, traj, observables.signals(m, traj), exact,
                                         exact_table, grid=1e-6))
    ratio = found[0]["signals_rel_l2"] / found[1]["signals_rel_l2"]
    assert 3.0 < ratio < 5.0
    # the energy error falls 4x too (within 25 %: it is the largest deviation over the run)
    assert found[0]["energy_rel_error"] / found[1]["energy_rel_error"] == pytest.approx(4, rel=0.25)


@pytest.mark.parametrize("change,key", [
    ({"timesteps": {"smallest": 1e-6, "largest": 1e-9}}, "timesteps"),
    ({"grid": 3e-6}, "grid"),
    ({"converged": {"tolerance": 1e-13, "richardson_timesteps": [1e-9, 2e-9]}},
     "converged.richardson_timesteps"),
    ({"output_intervals": {"timestep": 1e-8, "intervals": [1.5e-8]}}, "output_intervals"),
])
def test_a_study_the_schema_accepts_but_cannot_run_is_a_one_line_error(tmp_path, change, key):
    import yaml

    from analysis import paths
    from analysis.errors import InputError
    from analysis.studies.accuracy import study as accuracy_study
    config = {**yaml.safe_load(paths.ACCURACY_STUDY.read_text()), **change}
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(config))
    with pytest.raises(InputError, match=key) as error:
        accuracy_study.load_config(path)
    assert str(path) in str(error.value) and "fix:" in str(error.value)
