"""The accuracy study of one scene: every method over a timestep sweep, the adaptive
integrator over its tolerance, and an output-interval sweep, each run measured against
the scene's converged answer (analysis.measure.accuracy).

The study bypasses the timestep guard on purpose: it runs past the accurate range to
find where each method breaks down, records the first run that does, and stops that
method's sweep there. A chaotic scene is studied up to its predictability horizon.
"""

import math
import tempfile

import pandas as pd

from analysis import runner
from analysis.engines import adaptive, reference
from analysis.engines.lammps import Series
from analysis.errors import EngineError, InputError
from analysis.measure import accuracy, observables
from analysis.model import chain
from analysis.setup.scenes import is_whole
from analysis.setup.schema import load_validated

COLUMNS = ["scene", "sweep", "engine", "integrator", "timestep_s", "output_interval_s",
           "tolerance", "wall_peak_N", "wall_peak_rel_error", "wall_peak_time_error_s",
           "sampled_wall_peak_N", "sampled_wall_peak_rel_error", "signals_rel_l2",
           "energy_rel_error", "steps", "wall_clock_s", "time_scale_s", "chaotic", "status"]


def load_config(path) -> dict:
    """The study's configuration: the schema, then what the schema cannot say (one-line
    InputError naming the file and key)."""
    config = load_validated(path, "accuracy.schema.json")
    sweep, grid = config["timesteps"], config["grid"]
    coarse, fine = config["converged"]["richardson_timesteps"]
    problems = []
    if sweep["smallest"] > sweep["largest"]:
        problems.append(("timesteps", "smallest is larger than largest", "swap them"))
    for dt in accuracy.ladder(**sweep):
        if not (is_whole(grid / dt) if dt <= grid else is_whole(dt / grid)):
            problems.append(("grid", f"{grid:g} s and the sweep's timestep {dt:g} s are not "
                             "whole multiples of one another", "use a grid of 1e-6 s with a "
                             "1-2-5 ladder from 1e-9 s"))
            break
    if not fine < coarse:
        problems.append(("converged.richardson_timesteps", f"[{coarse:g}, {fine:g}]: the second "
                         "must be smaller than the first", "give e.g. [2.0e-9, 1.0e-9]"))
    step = config["output_intervals"]["timestep"]
    for interval in config["output_intervals"]["intervals"]:
        if not is_whole(interval / step):
            problems.append(("output_intervals.intervals", f"{interval:g} s is not a whole "
                             f"number of timesteps of {step:g} s", "use multiples of it"))
            break
    if problems:
        key, problem, fix = problems[0]
        raise InputError(path, key, problem, fix)
    return config


def study_duration(scene, config) -> tuple[float, float | None]:
    """The duration studied (s) and the scene's predictability horizon (s, None if the whole
    run is predictable): the run, or the horizon if shorter, rounded down to a whole number
    of the study's longest output interval."""
    model = chain.build(scene)
    table = observables.signals(model, reference.simulate(model))
    horizon = runner.predictability_horizon(model, table)
    longest = max([config["grid"], config["timesteps"]["largest"],
                   *config["output_intervals"]["intervals"]])
    until = min(scene.run.duration, horizon)
    duration = math.floor(until / longest + 1e-9) * longest
    return duration, (horizon if horizon < scene.run.duration else None)


def _run(model, engine: str, integrator: str, tolerance=None):
    """One run without the guards (the study looks for the breakdown); None if the engine
    failed, with its error text. LAMMPS writes every series slim (Series.whole): the study
    reads the series alone, which the slim dumps give bit for bit, read without MDAnalysis."""
    try:
        if integrator == "adaptive":
            return adaptive.simulate(model, rtol=tolerance), ""
        if engine == "reference":
            return reference.simulate(model, integrator=integrator), ""
        with tempfile.TemporaryDirectory() as workdir:  # every series, written slim
            return runner.run_lammps_engine(model, workdir, check=False,
                                            series=Series.whole(model.n_bodies)), ""
    except EngineError as exc:
        return None, str(exc)


def _row(scene_name, sweep, engine, integrator, model, traj, error_text, exact, grid,
         chaotic: bool, tolerance=None, table=None) -> dict:
    """One run's row; table: its signals, if already computed."""
    run = model.scene.run
    row = {"scene": scene_name, "sweep": sweep, "engine": engine, "integrator": integrator,
           "timestep_s": run.timestep, "output_interval_s": run.output_interval,
           "tolerance": tolerance, "time_scale_s": model.shortest_time_scale(),
           "chaotic": chaotic}
    if traj is None:
        return {**row, **{k: math.nan for k in COLUMNS if k not in row}, "status": error_text}
    table = observables.signals(model, traj) if table is None else table
    errors = accuracy.run_errors(model, traj, table, *exact, grid)
    if integrator == "adaptive":
        row["timestep_s"] = traj.timestep_s  # its mean step
    return {**row, **errors, "steps": traj.steps, "wall_clock_s": traj.wall_clock_s,
            "status": "broken" if accuracy.broken(errors) else "ok"}


def study_scene(scene_path, config) -> tuple[pd.DataFrame, dict]:
    """The study's rows for one scene, and its converged answer."""
    scene = runner.load_scene(scene_path)
    grid = config["grid"]
    duration, horizon = study_duration(scene, config)
    chaotic = horizon is not None
    base = scene.with_run(timestep=grid, duration=duration, output_interval=grid)
    converged_model = chain.build(base)
    tight = config["converged"]["tolerance"]
    converged = adaptive.simulate(converged_model, rtol=tight)
    exact = (converged, observables.signals(converged_model, converged))
    rows = []
    kept = {}  # reference Verlet at the Richardson timesteps: the converged record's check
    richardson = config["converged"]["richardson_timesteps"]

    def at(timestep, interval=None):
        interval = interval or max(grid, timestep)
        return chain.build(base.with_run(timestep=timestep, output_interval=interval))

    for method in config["methods"]:
        engine, integrator = method["engine"], method["integrator"]
        for dt in accuracy.ladder(**config["timesteps"]):
            model = at(dt)
            traj, text = _run(model, engine, integrator)
            table = observables.signals(model, traj) if traj is not None else None
            if (engine, integrator) == ("reference", "verlet") and dt in richardson:
                kept[dt] = (traj, table)
            rows.append(_row(scene.name, "timestep", engine, integrator, model, traj, text,
                             exact, grid, chaotic, table=table))
            if rows[-1]["status"] != "ok":
                break
    for tolerance in config["adaptive_tolerances"]:
        traj, text = _run(converged_model, "reference", "adaptive", tolerance)
        rows.append(_row(scene.name, "tolerance", "reference", "adaptive", converged_model, traj,
                         text, exact, grid, chaotic, tolerance))
    sweep = config["output_intervals"]
    for interval in sweep["intervals"]:
        model = at(sweep["timestep"], interval)
        traj, text = _run(model, "reference", "verlet")
        rows.append(_row(scene.name, "output_interval", "reference", "verlet", model, traj,
                         text, exact, grid, chaotic))
    table = pd.DataFrame(rows, columns=COLUMNS)
    return table, _converged_record(scene, converged_model, converged, exact[1], config,
                                    duration, horizon, kept)


def _converged_record(scene, model, converged, exact_table, config, duration,
                      horizon, kept: dict) -> dict:
    """The converged answer's wall peak, and how it is known to be converged: the adaptive
    answer at 10x the tolerance, and the Richardson extrapolation of velocity Verlet from
    two small timesteps, agree with it (wall peak, and relative L2 of the sampled forces).
    kept: the sweep's Verlet runs (trajectory, signals) by timestep, reused when present."""
    peak, when = observables.step_wall_peak(converged)
    tight = config["converged"]["tolerance"]
    loose = adaptive.simulate(model, rtol=tight * 10.0)
    loose_table = observables.signals(model, loose)
    grid = config["grid"]
    runs = []
    for dt in config["converged"]["richardson_timesteps"]:
        traj, table = kept.get(dt, (None, None))
        if traj is None:  # not among the sweep's runs (or it failed there)
            verlet_model = chain.build(model.scene.with_run(timestep=dt))
            traj = reference.simulate(verlet_model)
            table = observables.signals(verlet_model, traj)
        runs.append((dt, traj, table))
    (coarse_dt, coarse, coarse_table), (fine_dt, fine, fine_table) = runs
    ratio = coarse_dt / fine_dt
    extrapolated = accuracy.richardson(observables.step_wall_peak(coarse)[0],
                                       observables.step_wall_peak(fine)[0], ratio)
    columns = [c for c in fine_table.columns if c.endswith("_N")]
    extrapolated_table = fine_table.copy()
    extrapolated_table[columns] = accuracy.richardson(coarse_table[columns], fine_table[columns],
                                                      ratio)
    agreement = abs(extrapolated - peak) / peak if peak > 0 else math.nan
    return {"scene": scene.name, "wall_peak_N": peak, "wall_peak_time_s": when,
            "method": f"DOP853 at rtol {tight:g} with every contact onset and separation "
                      "located as an event (analysis.engines.adaptive)",
            "duration_s": duration, "predictability_horizon_s": horizon,
            "time_scale_s": model.shortest_time_scale(),
            "self_agreement": {
                "tolerance": tight * 10.0,
                "wall_peak": (abs(observables.step_wall_peak(loose)[0] - peak) / peak
                              if peak > 0 else math.nan),
                "signals_rel_l2": accuracy.signals_error(model, loose_table, exact_table, grid)},
            "richardson_verlet": {
                "timesteps_s": [coarse_dt, fine_dt], "wall_peak_N": extrapolated,
                "wall_peak": agreement,
                "signals_rel_l2": accuracy.signals_error(model, extrapolated_table, exact_table,
                                                         grid)},
            "agreeing_digits": (math.floor(-math.log10(agreement)) if agreement > 0 else
                                16 if agreement == 0 else None)}
