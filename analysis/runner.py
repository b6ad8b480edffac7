"""The run layer: one scene in one engine, checked, in memory. What the command line, the API,
the pipeline's steps and the studies run a scene through.

    load_scene     : a scene file, with the run's timestep or duration overridden
    checked_model  : the model, once the output, cost, memory and timestep guards accept it
    run_engine     : a model's trajectory in the reference integrator or LAMMPS (health-checked)
    lammps_installation, lammps_record : the LAMMPS this process runs (checked), its provenance
    reference_signals : a reference run reduced to its signals as it goes
    predictability_horizon, warnings_of (with arrival_warnings), auto_scene (--timestep auto)
    simulate       : all of it: load, guard, build, run, horizon, warnings, summary
    prepare_both, run_both, both_summary : a scene in both engines (the run command)

Each function imports what it uses inside its body: a caller pays only for what it runs,
and analysis.pipeline.dependencies follows those imports function by function.
"""

import math
import re
from pathlib import Path

from analysis import paths


def load_scene(scene_path, timestep: float | None = None, duration: float | None = None):
    """The scene of a file, with the run's timestep or duration overridden if given."""
    from analysis.setup import scenes
    scene = scenes.load(scene_path)
    if timestep is not None or duration is not None:
        scene = scene.with_run(timestep=timestep, duration=duration)
    return scene


MAX_HOURS = 1.0  # a run estimated to take longer is refused unless --max-hours allows it
# A run estimated to write more (GB, 1e9 bytes; analysis.engines.cost.output_bytes) is refused
# unless --max-output-gb allows it: the paper's longest runs write under 50 MB (10 ms every
# 1 us, LAMMPS' dumps included), while a slip of run.duration or run.output_interval (1.0 for
# 1.0e-3 s) writes gigabytes before anyone looks.
MAX_OUTPUT_GB = 1.0


def checked_model(scene, engine: str, max_hours: float = MAX_HOURS, timestep_key="run.timestep",
                  keep_trajectory: bool = True, max_output_gb: float = MAX_OUTPUT_GB,
                  accept_inaccurate: bool = False):
    """The scene's model, once the output, cost and timestep guards accept it.

    Refused (InputError, before anything is written): a run estimated to write more than
    max_output_gb, to need more memory than the machine has free or to take more than
    max_hours (analysis.engines.cost), or a timestep beyond the accurate range of
    analysis.model.limits (with accept_inaccurate, beyond the stable range only: a
    convergence study runs inaccurate timesteps on purpose, and inaccurate_warnings says by
    how much)."""
    import psutil

    from analysis.engines import cost
    from analysis.errors import InputError
    from analysis.model import chain, limits
    written = cost.output_bytes(scene, engine, keep_trajectory) / 1e9
    if written > max_output_gb:
        raise InputError(scene.path, "run.output_interval",
                         f"run.duration {scene.run.duration:g} s sampled every "
                         f"run.output_interval {scene.run.output_interval:g} s "
                         f"({cost.samples(scene):.3g} samples of {scene.bead_count + 1} bodies) "
                         f"would write about {written:.3g} GB, over the limit of "
                         f"{max_output_gb:g} GB", "lengthen run.output_interval or shorten "
                         "run.duration, or allow it with --max-output-gb")
    need = cost.memory_bytes(scene, engine, keep_trajectory)
    free = psutil.virtual_memory().available
    if need > free:
        raise InputError(scene.path, "run", f"the run needs about {need / 2**30:.3g} GiB, "
                         f"{free / 2**30:.1f} GiB are free", "shorten run.duration, lengthen "
                         "run.output_interval, use fewer beads, or (reference) --signals-only")
    hours = cost.seconds(scene, engine) / 3600.0
    if hours > max_hours:
        raise InputError(scene.path, "run", f"the run would take about {hours:.3g} h "
                         f"({scene.run.steps:.3g} steps of {scene.bead_count + 1} bodies), over "
                         f"the limit of {max_hours:g} h", "shorten run.duration, or allow it "
                         "with --max-hours")
    model = chain.build(scene)  # after the estimates: a huge chain is refused before it is built
    limit = limits.accurate_timestep(model)
    if scene.run.timestep > limit and not (
            accept_inaccurate and scene.run.timestep <= limits.stable_timestep(model)):
        _refuse_timestep(model, limit, timestep_key, accept_inaccurate)
    return model


def inaccurate_warnings(model) -> list[str]:
    """A warning, with the wall peak's error the accuracy study's error model predicts, when
    the timestep is beyond the accurate range (only --accept-inaccurate lets such a run
    through checked_model); none within it."""
    from analysis.measure import auto_timestep
    from analysis.model import limits
    dt, limit = model.scene.run.timestep, limits.accurate_timestep(model)
    if dt <= limit:
        return []
    predicted = auto_timestep.timestep_error(model)["predicted_wall_peak_rel_error"]
    error = ("no wall peak to predict an error for" if predicted is None else
             f"the accuracy study's error model predicts a wall-peak relative error of "
             f"{predicted:.2g}")
    return [f"timestep {dt:g} s is outside the accurate range (accurate up to {limit:.3g} s), "
            f"run as --accept-inaccurate asks: {error} (a chaotic scene amplifies it past its "
            "predictability horizon)"]


def _refuse_timestep(model, limit: float, key: str, accept_inaccurate: bool = False) -> None:
    """Refuse (InputError) a timestep beyond the accurate limit (s). The advice never contradicts
    the settings: the timestep it names is within the limit and divides run.output_interval
    (scenes.short_timestep), and when the timestep would be accurate but for masses off their
    materials' densities or a striker outside its plausible range (plausibility.mass_slips),
    it names the masses, not the timestep, as the cause."""
    from analysis.errors import InputError
    from analysis.model import chain, limits
    from analysis.setup import plausibility, scenes
    scene = model.scene
    dt, stable = scene.run.timestep, limits.stable_timestep(model)
    what = "unstable" if dt > stable else "outside the accurate range"
    problem = (f"timestep {dt:g} s is {what} for this scene (stable up to {stable:.3g} s at its "
               f"largest force, accurate up to {limit:.3g} s)")
    advice = f"use --timestep {scenes.short_timestep(scene.run.output_interval, limit)!r} or smaller"
    if dt <= stable:  # inaccurate: a convergence study may mean it
        advice += ", or run it anyway with --accept-inaccurate"
    elif accept_inaccurate:
        advice += " (--accept-inaccurate runs an inaccurate timestep, not an unstable one)"
    slips = plausibility.mass_slips(scene)
    if slips and dt <= limits.accurate_timestep(
            chain.build(plausibility.with_plausible_masses(scene))):
        raise InputError(scene.path, slips[0].key, f"{problem} only because of its masses: "
                         f"{slips[0].problem}: {slips[0].likely}",
                         f"{slips[0].fix}; only if the masses are meant, {advice}")
    raise InputError(scene.path, key, problem, advice)


def run_reference(model, check: bool = True, integrator: str = "verlet", collect=None):
    """The reference trajectory, checked as it goes by analysis.measure.health (RunError),
    with a progress bar on a terminal and a line on stderr when done. With collect, the
    trajectory is not kept: each chunk (the initial state, then its new samples from the
    row given) goes to collect(traj, row) and the last one is returned
    (analysis.engines.reference.simulate)."""
    from analysis import progress
    from analysis.measure import health
    run = model.scene.run
    if integrator == "adaptive":
        from analysis.engines import adaptive
        traj = adaptive.simulate(model)
        if check:
            health.check(model, traj)
    else:
        from analysis.engines import reference
        with progress.bar(run.steps, f"reference {model.scene.name}", "step") as shown:
            def on_chunk(traj, first):
                if check:
                    health.check(model, traj, first)
                if collect is not None:
                    collect(traj, first)
                shown.update(round(traj.time_s[-1] / run.timestep) - shown.n)

            traj = reference.simulate(model, on_chunk=on_chunk, integrator=integrator,
                                      keep_trajectory=collect is None)
    progress.note(f"reference ({integrator}): {model.scene.name}: {traj.steps} steps of "
                  f"{run.timestep:g} s in {traj.wall_clock_s:.3g} s")
    return traj


def reference_signals(model, check: bool = True, integrator: str = "verlet"):
    """The reference run reduced to its signals table as it goes (memory follows the output,
    not the chain's length), its last chunk's trajectory, and its largest overlap."""
    import pandas as pd

    from analysis.measure import health, observables
    pieces, overlaps = [], []

    def collect(traj, row):
        pieces.append(observables.signals(model, traj).iloc[row:])
        overlaps.append(health.largest_overlap(model, traj.rows(slice(row, None))))

    if integrator == "adaptive":  # no fixed chunks: its (short) trajectory, reduced at the end
        traj = run_reference(model, check, integrator)
        collect(traj, 0)
    else:
        traj = run_reference(model, check, integrator, collect)
    return traj, pd.concat(pieces, ignore_index=True), max(overlaps)


LOOP_NOTE = "(its loop time"  # the line run_lammps_engine writes for each run: loop_times


def loop_times(log_text: str) -> list[float]:
    """LAMMPS' loop time (s) of each run a step's log reports (run_lammps_engine's line)."""
    return [float(t) for t in re.findall(
        rf"^lammps: .*: \d+ steps in (\S+) s {re.escape(LOOP_NOTE)}", log_text, re.MULTILINE)]


def run_lammps_engine(model, workdir, check: bool = True, keep_dumps: bool = False,
                      series=None):
    """Render, run and parse LAMMPS in workdir, in the LAMMPS chosen for this process
    (analysis.engines.lammps.installation: refused in one line, InputError, before anything
    is written if it cannot run the inputs; rendered in its version's syntax); the finished
    run checked by health (a slim run, of series (analysis.engines.lammps.Series): on what it
    wrote and its thermo's energy, health.check_written). The dumps
    are deleted once read unless keep_dumps (the trajectory holds every number they do).
    Progress bars on a terminal (lmp's steps from its progress file, then the dumps' frames),
    and a line on stderr for each part."""
    import time

    from analysis import progress
    from analysis.engines.lammps import dumps, render, run
    from analysis.measure import health
    steps = model.scene.run.steps
    chosen = lammps_installation()  # once: it reads the installed packages' metadata
    render.render(model, workdir, syntax=chosen.syntax, series=series)
    with progress.bar(steps, f"lammps {model.scene.name}", "step") as shown:
        run.run(workdir, on_step=lambda step: shown.update(step - shown.n), choice=chosen.choice)
    log = Path(workdir) / paths.LAMMPS_LOG
    progress.note(f"lammps: {model.scene.name}: {steps} steps in {dumps.loop_time(log):.3g} s "
                  f"{LOOP_NOTE}; {log.name} shows the energies and the largest contact force)")
    start = time.perf_counter()
    traj = dumps.parse(model, workdir, series)
    progress.note(f"lammps: {model.scene.name}: read {traj.time_s.size} frames of its "
                  f"{'slim ' if series else ''}dumps in {time.perf_counter() - start:.3g} s")
    if check and series is None:
        health.check(model, traj)
    elif check:
        health.check_written(model, traj, series, dumps.thermo(log))
    if not keep_dumps:
        for name in (paths.ATOMS_DUMP, paths.CONTACTS_DUMP):
            (Path(workdir) / name).unlink(missing_ok=True)
    return traj


def check_integrator(engine: str, integrator: str, path, key: str = "--integrator") -> None:
    """LAMMPS integrates with velocity Verlet only (fix nve); the reference with any."""
    from analysis.engines import INTEGRATORS
    from analysis.errors import InputError
    if integrator not in INTEGRATORS:
        raise InputError(path, key, f"unknown integrator {integrator!r}",
                         f"choose one of {', '.join(INTEGRATORS)}")
    if engine == "lammps" and integrator != "verlet":
        raise InputError(path, key, f"LAMMPS integrates with velocity Verlet (fix nve) only, "
                         f"not {integrator}", "use --engine reference, or --integrator verlet")


def run_engine(model, engine: str, workdir=None, check: bool = True, integrator="verlet",
               keep_dumps: bool = False, series=None):
    """Trajectory of the model in one engine; LAMMPS keeps its files in workdir (a scratch
    folder, removed afterwards, if None), its dumps only with keep_dumps; given series
    (analysis.engines.lammps.Series), a slim LAMMPS run that writes only those."""
    import tempfile

    from analysis.engines import ENGINES
    check_integrator(engine, integrator, model.scene.path)
    if engine == "reference":
        return run_reference(model, check, integrator)
    if engine == "lammps" and workdir is None:
        with tempfile.TemporaryDirectory(prefix="lammps-") as tmp:
            return run_lammps_engine(model, Path(tmp) / "run", check, series=series)
    if engine == "lammps":
        return run_lammps_engine(model, workdir, check, keep_dumps, series)
    raise ValueError(f"unknown engine {engine!r}; choose one of {ENGINES}")


def warnings_of(model, overlap: tuple[float, str], horizon: float | None, peak_time: float,
                verified: bool = False) -> list[str]:
    """What the summary says the user cannot take at face value (overlap: the run's largest,
    health.largest_overlap). A timestep verified on the scene (--timestep auto) needs no
    warning from the steps-per-contact-time rule of thumb."""
    from analysis.measure import health
    from analysis.model import limits
    from analysis.setup import plausibility
    found = [] if verified else limits.timestep_warnings(model)
    found += inaccurate_warnings(model)
    found += plausibility.warnings(model.scene)  # unit slips that can still make sense to run
    found += arrival_warnings(model)
    found += health.overlap_warnings(overlap)
    if horizon is not None and peak_time > horizon:
        found.append(f"the wall peak at {peak_time * 1e3:.4g} ms comes after the predictability "
                     f"horizon ({horizon * 1e3:.4g} ms): the scene is chaotic there, and a tiny "
                     "change of the striker's speed moves the peak; only an ensemble of runs "
                     "gives a number to report")
    return found


def arrival_warnings(model) -> list[str]:
    """A warning when run.duration ends before the striker's pulse can reach the wall
    (limits.wall_arrival_time: an estimate that errs early, so the warning does not fire on a
    run whose pulse arrives); none without a wall or a pulse."""
    from analysis.model import limits
    arrival, duration = limits.wall_arrival_time(model), model.scene.run.duration
    if arrival is None or duration >= arrival:
        return []
    longer = 10.0 ** math.ceil(math.log10(arrival / duration))  # the power of 10 that reaches
    return [f"run.duration: {duration:g} s ends before the striker's pulse reaches the wall "
            f"({arrival:.3g} s after impact at the earliest, by an estimate that errs early): "
            f"the wall force holds no pulse; likely an exponent off "
            f"({duration:g} for {duration * longer:g}); fix: make run.duration several times "
            f"{arrival:.2g} s (the paper's runs: 2 ms, 10 ms for the 63 g rod)"]


def twin_signals(model, integrator: str = "verlet"):
    """The signals of the model's twin: its reference run with the striker's speed scaled by
    1 + PERTURBATION (analysis.measure.compare), integrated as given."""
    from analysis.measure import compare
    from analysis.model import chain
    from analysis.setup import scenes
    twin_model = chain.build(scenes.with_striker_speed_scaled(model.scene,
                                                              1.0 + compare.PERTURBATION))
    return reference_signals(twin_model, check=False, integrator=integrator)[1]


def predictability_horizon(model, reference_table, integrator: str = "verlet") -> float:
    """The horizon (s) of the model from its reference run's signals and its twin's
    (twin_signals), integrated the same way (else the two would differ by their
    integrators' errors, not by chaos)."""
    from analysis.measure import compare
    return compare.predictability_horizon(reference_table, twin_signals(model, integrator))


AUTO = "auto"  # --timestep auto: the largest timestep the error model gives for a tolerance
TOLERANCE = 1e-4  # default wall-peak tolerance of --timestep auto


def auto_scene(scene, tolerance: float, integrator: str, max_hours: float = MAX_HOURS,
               max_output_gb: float = MAX_OUTPUT_GB):
    """The scene at the timestep the accuracy study's error model recommends for a wall-peak
    tolerance, checked on the scene (analysis.measure.auto_timestep), and what the summary
    records of the choice. The checking runs are guarded like the run (cost, memory) first."""
    from analysis.errors import InputError
    from analysis.measure import auto_timestep
    from analysis.model import chain
    if not (math.isfinite(tolerance) and 0.0 < tolerance < 1.0):
        raise InputError(scene.path, "--tolerance", f"{tolerance!r} is not a relative error "
                         "between 0 and 1", "give e.g. --tolerance 1e-4")
    model = chain.build(scene)
    first, _ = auto_timestep.recommended_timestep(model, tolerance, integrator)
    checked_model(scene.with_run(timestep=first / 2.0), "reference", max_hours, "--timestep",
                  keep_trajectory=False, max_output_gb=max_output_gb)
    choice = auto_timestep.verified_timestep(model, tolerance, integrator)
    chosen = {"tolerance": tolerance, **{k: v for k, v in choice.items() if k != "timestep_s"}}
    return scene.with_run(timestep=choice["timestep_s"]), chosen



def lammps_installation():
    """The LAMMPS this process runs (analysis.engines.lammps.installation.current): a command
    that cannot run the inputs is refused here (InputError, one line naming it)."""
    from analysis.engines.lammps import installation
    return installation.current()


def lammps_record() -> dict:
    """What the provenance says of the LAMMPS this process runs: its command, resolved path,
    version and where the choice came from."""
    return lammps_installation().record()


def lammps_in_scratch(model, series=None):
    """One LAMMPS run of a model in a scratch folder of its own, removed afterwards (a slim
    one, given series: run_engine)."""
    return run_engine(model, "lammps", series=series)


def prepare(scene, engine: str = "reference", timestep=None, duration=None,
            max_hours: float = MAX_HOURS, integrator: str = "verlet",
            tolerance: float | None = None, signals_only: bool = False,
            max_output_gb: float = MAX_OUTPUT_GB, accept_inaccurate: bool = False):
    """The checked model of a scene (a file's path or a Scene) for a run, and what the
    summary records of the timestep's choice: every guard refuses it here, before anything
    runs or is written (InputError; accept_inaccurate: checked_model's). timestep AUTO picks
    the largest timestep the accuracy study's error model predicts to give the wall peak
    within tolerance (relative), checked on the scene (auto_scene)."""
    from analysis.errors import InputError
    auto = timestep == AUTO
    key = "--timestep" if timestep is not None else "run.timestep"
    if isinstance(scene, str | Path):
        scene = load_scene(scene, None if auto else timestep, duration)
    elif (timestep is not None and not auto) or duration is not None:
        scene = scene.with_run(timestep=None if auto else timestep, duration=duration)
    check_integrator(engine, integrator, scene.path)
    if signals_only and (engine != "reference" or integrator == "adaptive"):
        raise InputError(scene.path, "--signals-only", "only the reference's fixed-step "
                         "integrators reduce a run to its signals as it goes",
                         "use --engine reference with --integrator verlet or yoshida4")
    if tolerance is not None and not auto:
        raise InputError(scene.path, "--tolerance", "it applies to --timestep auto only",
                         "add --timestep auto, or drop --tolerance")
    if engine == "lammps":
        lammps_installation()  # refused before any guard's estimate or run
    chosen = {}
    if auto:
        scene, chosen = auto_scene(scene, TOLERANCE if tolerance is None else tolerance,
                                   integrator, max_hours, max_output_gb)
    return checked_model(scene, engine, max_hours, key, keep_trajectory=not signals_only,
                         max_output_gb=max_output_gb,
                         accept_inaccurate=accept_inaccurate), chosen


def run(model, engine: str = "reference", workdir=None, chosen: dict | None = None,
        integrator: str = "verlet", signals_only: bool = False, keep_dumps: bool = False
        ):
    """A prepared model's run in one engine, health-checked as it goes (RunError), with its
    predictability horizon (a reference twin run with the striker's speed perturbed) and
    warnings in its summary. LAMMPS works in workdir (a scratch folder, removed after, if
    None). signals_only (reference, fixed-step integrators): the run is reduced to its
    signals as it goes, so memory follows the output, not the chain's length times the
    samples."""
    made = _engine_run(model, engine, workdir, integrator, signals_only, keep_dumps)
    # LAMMPS' horizon is the reference's: the twin must differ from its run by the
    # perturbation alone, so both are reference runs, with LAMMPS' integrator
    reference_table = made[1] if engine == "reference" else reference_signals(model)[1]
    horizon = predictability_horizon(model, reference_table,
                                     integrator if engine == "reference" else "verlet")
    return _checked_run(model, *made, horizon, chosen or {}, signals_only)


def _engine_run(model, engine: str, workdir=None, integrator: str = "verlet",
                signals_only: bool = False, keep_dumps: bool = False):
    """One engine's trajectory (with signals_only, its last chunk's: the signals were
    reduced as it went), signals table and largest overlap."""
    from analysis.measure import health, observables
    if signals_only:
        return reference_signals(model, integrator=integrator)
    traj = run_engine(model, engine, workdir, integrator=integrator, keep_dumps=keep_dumps)
    return traj, observables.signals(model, traj), health.largest_overlap(model, traj)


def _checked_run(model, traj, table, overlap, horizon: float, chosen: dict,
                 signals_only: bool = False):
    """The Run of a finished engine run: its summary with the horizon, the timestep's choice
    and the warnings."""
    from analysis.measure import health, observables
    found = warnings_of(model, overlap, horizon, observables.step_wall_peak(traj)[1],
                        verified=bool(chosen) and chosen["verified"])
    if chosen and not chosen["verified"] and math.isinf(chosen["estimated_wall_peak_rel_error"]):
        found.append(f"--timestep auto: the pulse does not reach the wall within the run, so "
                     f"there is no wall peak to check the timestep on; "
                     f"{model.scene.run.timestep:g} s is the error model's choice, unverified")
    elif chosen and not chosen["verified"]:
        found.append(f"--timestep auto: the wall peak's error at {model.scene.run.timestep:g} "
                     f"s is estimated at {chosen['estimated_wall_peak_rel_error']:.2g}, over "
                     f"the tolerance {chosen['tolerance']:g}, after halving checks (a "
                     "chaotic scene amplifies every error; see the predictability horizon)")
    summary = {**observables.summary(model, traj, table), **chosen,
               "predictability_horizon_s": horizon,
               "energy_drift": health.energy_drift(model, table),
               "largest_overlap_ratio": overlap[0], "largest_overlap_at": overlap[1],
               "trajectory_kept": not signals_only, "warnings": found}
    from analysis.measure.runs import Run
    return Run(model, None if signals_only else traj, table, summary)


def prepare_both(scene, timestep=None, duration=None, max_hours: float = MAX_HOURS,
                 tolerance: float | None = None, max_output_gb: float = MAX_OUTPUT_GB,
                 accept_inaccurate: bool = False):
    """The checked model of a scene for a run in both engines (velocity Verlet, LAMMPS'
    integrator), and what the summary records of the timestep's choice: prepare's guards for
    the reference, then LAMMPS' own cost and memory guards at the timestep chosen, so either
    refusal comes before anything runs."""
    model, chosen = prepare(scene, "reference", timestep, duration, max_hours,
                            tolerance=tolerance, max_output_gb=max_output_gb,
                            accept_inaccurate=accept_inaccurate)
    # the timestep passed the guard above
    prepare(model.scene, "lammps", max_hours=max_hours, max_output_gb=max_output_gb,
            accept_inaccurate=accept_inaccurate)
    return model, chosen


def run_both(model, workdir=None, chosen: dict | None = None, keep_dumps: bool = False):
    """A prepared model's runs in the reference and in LAMMPS (its files in workdir), each as
    run makes it, and the twin's signals (the comparison's perturbed run). One reference run
    and one twin serve both: run would make them again for LAMMPS' horizon."""
    from analysis.measure import compare
    reference = _engine_run(model, "reference")
    twin = twin_signals(model)
    horizon = compare.predictability_horizon(reference[1], twin)
    lammps = _engine_run(model, "lammps", workdir, keep_dumps=keep_dumps)
    return (_checked_run(model, *reference, horizon, chosen or {}),
            _checked_run(model, *lammps, horizon, chosen or {}), twin)


def both_summary(reference, lammps, comparison: dict, chosen: dict | None = None) -> dict:
    """The record of a scene's runs in both engines (run_both) and their comparison
    (analysis.measure.compare.compare): each wall peak over every step, their agreement, the
    timestep's estimated error, each run's warnings and wall-clock time."""
    from analysis.measure import auto_timestep, compare
    runs = {"reference": reference, "lammps": lammps}
    return {"scene": reference.model.scene.name,
            "timestep_s": reference.summary["timestep_s"], "steps": reference.summary["steps"],
            "duration_s": reference.model.scene.run.duration,
            "wall_peak_N": {e: r.summary["wall_peak_N"] for e, r in runs.items()},
            "wall_peak_time_s": {e: r.summary["wall_peak_time_s"] for e, r in runs.items()},
            "agreement": compare.agreement(comparison),
            "timestep": auto_timestep.timestep_error(reference.model, chosen),
            "warnings": {e: r.warnings for e, r in runs.items()},
            "wall_clock_s": {e: r.summary["wall_clock_s"] for e, r in runs.items()}}


def simulate(scene, engine: str = "reference", workdir=None, timestep=None, duration=None,
             max_hours: float = MAX_HOURS, integrator: str = "verlet",
             tolerance: float | None = None, signals_only: bool = False,
             keep_dumps: bool = False, max_output_gb: float = MAX_OUTPUT_GB,
             accept_inaccurate: bool = False):
    """One scene (a file's path or a Scene) in one engine, checked: prepare, then run."""
    model, chosen = prepare(scene, engine, timestep, duration, max_hours, integrator,
                            tolerance, signals_only, max_output_gb, accept_inaccurate)
    return run(model, engine, workdir, chosen, integrator, signals_only, keep_dumps)
