"""The steps of the pipeline, each reading and writing files: what the CLI and the Snakefile
call, one function per command.

    simulate       : one scene in one engine, with guards, horizon and warnings, into a folder
    run            : one scene in both engines, compared and plotted, into a folder
    plot           : the figures of a folder simulate or run wrote
    reference_run  : the pipeline's reference run and its perturbed twin (signals only)
    lammps_run     : render, run lmp, parse the dumps (then deleted), into a run folder; then
                     (given the results root) compare_scene
    compare_scene  : compare a scene's three runs (its comparison.json)
    scene_figures  : a scene's force stack and space-time map (the rule scene_figures)
    scene_outputs  : compare_scene, then scene_figures, in one process (by hand)
    accuracy_scene, accuracy : the accuracy study (one scene; across scenes)
    disagreements  : each disagreement with the paper examined (its study's runs, figure)
    ensembles      : the chaotic scenes as ensembles in both engines; their claims decided on them
    claims_timestep: every claim at its scenes' timesteps and at half of them
    design_job, design_rank, design_ensemble, design: the design search (its jobs; merged and
                     the best written as scenes; a shock scene's realisations; the verdict)
    summary_figures, report, calibrate
    integrate, render, run_lammps, parse, signals, compare, scene_figures: the single steps,
                   for use by hand (e.g. to inspect a rendered LAMMPS input)

Each step imports what it uses inside its body: a step costs only its own imports at
start-up, and analysis.pipeline.dependencies reads those imports to give each Snakemake
rule exactly the code it depends on.
"""

import json
import os
import sys
from pathlib import Path

from analysis import paths, runner
from analysis.files import atomic_write, write_json
from analysis.runner import MAX_HOURS, MAX_OUTPUT_GB


def save_trajectory(model, traj, path) -> None:
    """The trajectory of a run of model, as its H5MD file (Trajectory.save), written atomically."""
    atomic_write(path, lambda tmp: traj.save(tmp, model))


def write_signals(model, traj, out, extra: dict | None = None, table=None,
                  columns: list[str] | None = None, signals_file: bool = True,
                  lammps: dict | None = None) -> dict:
    """Write out/summary.json (with extra keys) and out/signals.csv (only those columns, if
    given; none without signals_file) from a trajectory (and its signals table, if already
    computed); return the summary. lammps: as write_summary's."""
    from analysis.measure import observables
    table = observables.signals(model, traj) if table is None else table
    return write_summary(model, {**observables.summary(model, traj, table), **(extra or {})},
                         out, table if signals_file else None, columns, lammps)


def write_summary(model, summary: dict, out, table=None, columns: list[str] | None = None,
                  lammps: dict | None = None) -> dict:
    """Write out/summary.json (the summary with its provenance, naming the LAMMPS that ran
    if lammps gives its record, runner.lammps_record) and, given the signals table,
    out/signals.csv (only those columns, if given); return the summary written."""
    from analysis import provenance
    summary = {**summary, "provenance": provenance.record(model.scene.path, paths.MATERIALS,
                                                          lammps=lammps)}
    if table is not None:
        kept = table if columns is None else table[columns]
        atomic_write(paths.signals_in(out), lambda p: write_table(kept, p))
    write_json(paths.summary_in(out), summary)
    return summary


def write_table(table, path) -> None:
    """A table of floats as CSV, every value to 17 significant digits (it reads back exactly):
    numpy's savetxt, 2.5x faster than pandas' to_csv with the same text."""
    import numpy as np
    with open(path, "w") as fh:
        fh.write(",".join(table.columns) + "\n")
        np.savetxt(fh, table.to_numpy(dtype=float), fmt="%.17g", delimiter=",")


def output_folder(out, key: str = "--out") -> Path:
    """out as a folder simulate may replace: not a file, in a writable place."""
    from analysis.errors import InputError
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise InputError(out, key, "is a file, not a folder", "give a folder name")
    parent = next((p for p in (out.parent, *out.parent.parents) if p.exists()), Path("."))
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(out, key, f"cannot write in {parent}", "give a folder you can write in")
    # os.access answers for the permission bits alone, and root passes them: /proc or a
    # read-only file system says yes, then the staged folder's mkdir fails. So an empty
    # folder is made in parent and removed, as staged_dir will make its own.
    import tempfile
    try:
        os.rmdir(tempfile.mkdtemp(dir=parent, prefix=f".{out.name}.probe-"))
    except OSError as exc:
        raise InputError(out, key, f"cannot create folders in {parent}: {exc.strerror}",
                         "give a folder you can write in") from None
    return out


def simulate(scene_path, engine: str, out, timestep=None, duration=None,
             max_hours: float = MAX_HOURS, integrator: str = "verlet",
             tolerance: float | None = None, signals_only: bool = False,
             keep_dumps: bool = False, max_output_gb: float = MAX_OUTPUT_GB,
             accept_inaccurate: bool = False) -> dict:
    """Simulate the scene (analysis.runner.simulate); write out/trajectory.h5md (not with
    signals_only), out/signals.csv and out/summary.json (and, for LAMMPS, its input, data and
    log in out/run/, and its dumps with keep_dumps). All files are written into a folder
    beside out that replaces it only when complete (files.staged_dir); a refused run leaves
    nothing. Each warning is also printed to stderr."""
    from analysis.files import staged_dir
    # the provenance names the scene by its absolute path: plot finds it from any folder
    model, chosen = runner.prepare(Path(scene_path).absolute(), engine, timestep, duration,
                                   max_hours, integrator, tolerance, signals_only, max_output_gb,
                                   accept_inaccurate)
    lammps = runner.lammps_record() if engine == "lammps" else None
    with staged_dir(output_folder(out)) as tmp:
        run = runner.run(model, engine, tmp / "run", chosen, integrator, signals_only,
                         keep_dumps)
        summary = write_simulated(run, tmp, lammps)
    for line in run.warnings:
        print(f"warning: {model.scene.path}: {line}", file=sys.stderr)
    return summary


def write_simulated(run, folder, lammps: dict | None = None) -> dict:
    """A checked run's folder, as simulate writes it: trajectory.h5md (if the run kept it),
    signals.csv and summary.json (LAMMPS' files are already in folder/run/; lammps: the
    record of the LAMMPS that ran, for the provenance); return the summary."""
    if run.trajectory is not None:
        save_trajectory(run.model, run.trajectory, paths.trajectory_in(folder))
    return write_summary(run.model, run.summary, folder, run.signals, lammps=lammps)


def run(scene_path, out, timestep=None, duration=None, max_hours: float = MAX_HOURS,
        tolerance: float | None = None, max_output_gb: float = runner.MAX_OUTPUT_GB,
        accept_inaccurate: bool = False) -> dict:
    """One scene in both engines (analysis.runner.prepare_both, run_both: simulate's guards,
    both refused before either runs) into the folder out: reference/ and lammps/ as simulate
    writes a run folder, comparison.json (analysis.measure.compare, as compare writes it),
    figures/ (plot) and summary.json (runner.both_summary). All of it is
    written into a folder beside out that replaces it only when complete."""
    from analysis import provenance
    from analysis.files import staged_dir
    from analysis.measure import compare as engines
    model, chosen = runner.prepare_both(Path(scene_path).absolute(), timestep, duration,
                                        max_hours, tolerance, max_output_gb,
                                        accept_inaccurate)  # as simulate's
    record = runner.lammps_record()
    with staged_dir(output_folder(out)) as tmp:
        reference, lammps, twin = runner.run_both(
            model, paths.engine_in(tmp, "lammps") / "run", chosen)
        for engine, made in (("reference", reference), ("lammps", lammps)):
            write_simulated(made, paths.engine_in(tmp, engine),
                            record if engine == "lammps" else None)
        comparison = engines.compare(lammps.signals, reference.signals, twin, lammps.summary,
                                     reference.summary)
        comparison["provenance"] = provenance.record(model.scene.path, paths.MATERIALS,
                                                     lammps=record)
        write_json(paths.comparison_in(tmp), comparison)
        plot(tmp, model.scene.path)
        summary = write_summary(model, runner.both_summary(reference, lammps, comparison,
                                                           chosen), tmp, lammps=record)
    return summary


def plot(folder, scene_path=None) -> list[Path]:
    """The force stack and space-time map of a folder simulate or run wrote (one engine or
    both: analysis.measure.results.RunFolders) into folder/figures/, staged: replaced only
    once both are drawn. No space-time map where no run kept its trajectory (said on
    stderr)."""
    from analysis.files import staged_dir
    from analysis.measure.results import RunFolders
    from analysis.plots import scene as figures
    source = RunFolders(folder, scene_path)
    engine = source.space_time_engine()
    with staged_dir(paths.figures_in(folder)) as tmp:
        drawn = figures.scene_figures(source, source.scene, tmp, source.horizon(), engine)
    if engine is None:
        print(f"note: {folder}: no space-time map: no run kept its {paths.TRAJECTORY} "
              "(simulate --signals-only)", file=sys.stderr)
    return [paths.figures_in(folder) / p.name for p in drawn]


def _saved(model, traj, folder: Path):
    """Save the trajectory in folder; return its signals table."""
    from analysis.measure import observables
    save_trajectory(model, traj, paths.trajectory_in(folder))
    return observables.signals(model, traj)


def _write_run(model, folder, engine_run, lammps=None) -> dict:
    """A pipeline run folder, staged: trajectory.h5md and summary.json (no signals.csv: the
    signals are a function of the trajectory, computed where they are read, see
    analysis.measure.results.run_signals). engine_run(tmp) gives the trajectory; lammps, if
    given, is the record of the LAMMPS that ran (runner.lammps_record)."""
    from analysis.files import staged_dir
    with staged_dir(output_folder(folder)) as tmp:
        traj = engine_run(tmp)
        return write_signals(model, traj, tmp, table=_saved(model, traj, tmp),
                             signals_file=False, lammps=lammps)


def reference_run(scene_path, out, twin_out=None) -> dict:
    """The pipeline's reference run of a scene into the run folder out, and, into twin_out,
    its twin with the striker's speed scaled by 1 + PERTURBATION (the predictability check:
    only its signals and summary, reduced as it goes), in the same process (the kernel is
    loaded once). Both are refused before either is written if the guards refuse them."""
    from analysis.files import staged_dir
    from analysis.measure import compare
    from analysis.setup import scenes
    scene = runner.load_scene(scene_path)
    model = runner.checked_model(scene, "reference")
    twin = None
    if twin_out is not None:
        twin = runner.checked_model(scenes.with_striker_speed_scaled(
            scene, 1.0 + compare.PERTURBATION),
                             "reference", keep_trajectory=False)
    summary = _write_run(model, out, lambda tmp: runner.run_reference(model))
    if twin is not None:
        with staged_dir(output_folder(twin_out)) as tmp:
            traj, table, _ = runner.reference_signals(twin, check=False)
            # the force signals only: all that the predictability horizon compares
            write_signals(twin, traj, tmp, {"trajectory_kept": False}, table,
                          ["time_s", *compare.force_columns(table)])
    return summary


def lammps_run(scene_path, out, results=None, keep_dumps: bool = False) -> dict:
    """The pipeline's LAMMPS run of a scene into the run folder out (its input, data and log
    in out/run/, and its dumps with keep_dumps); with results (the root holding the scene's
    reference runs), then the scene's comparison (compare_scene), in the same process."""
    model = runner.checked_model(runner.load_scene(scene_path), "lammps")
    record = runner.lammps_record()  # refused here, before anything is staged, if unusable
    summary = _write_run(model, out, lambda tmp: runner.run_lammps_engine(model, tmp / "run",
                                                                   keep_dumps=keep_dumps),
                         record)
    if results is not None:
        compare_scene(scene_path, results)
    return summary


def integrate(scene_path, out, perturb: float = 0.0, timestep=None, duration=None,
              integrator: str = "verlet") -> None:
    """The reference trajectory; perturb scales the striker's speed by 1 + perturb."""
    from analysis.setup import scenes
    scene = runner.load_scene(scene_path, timestep, duration)
    runner.check_integrator("reference", integrator, scene.path)
    if perturb:
        scene = scenes.with_striker_speed_scaled(scene, 1.0 + perturb)
    model = runner.checked_model(scene, "reference")
    save_trajectory(model, runner.run_reference(model, integrator=integrator), out)


def render(scene_path, out, timestep=None, duration=None) -> None:
    """The LAMMPS input and data files of a scene, in the syntax of the LAMMPS chosen for
    this process (runner.lammps_installation)."""
    from analysis.engines.lammps import render as lammps_input
    scene = runner.load_scene(scene_path, timestep, duration)
    lammps_input.render(runner.checked_model(scene, "lammps"), out,
                        syntax=runner.lammps_installation().syntax)


def run_lammps(workdir) -> None:
    from analysis.engines.lammps import run
    run.run(workdir)


def parse(scene_path, workdir, out, timestep=None, duration=None) -> None:
    from analysis.engines.lammps import dumps
    from analysis.measure import health
    from analysis.model import chain
    model = chain.build(runner.load_scene(scene_path, timestep, duration))
    traj = dumps.parse(model, workdir)
    health.check(model, traj)
    save_trajectory(model, traj, out)


def signals(scene_path, trajectory, out, timestep=None, duration=None) -> dict:
    from analysis.engines.trajectory import Trajectory
    from analysis.model import chain
    return write_signals(chain.build(runner.load_scene(scene_path, timestep, duration)),
                         Trajectory.load(trajectory), out)


def compare(lammps_dir, reference_dir, perturbed_dir, out, scene_path=None) -> dict:
    """Compare three run folders (summary.json, and signals.csv or trajectory.h5md: the scene
    is needed for the latter); write the comparison to out."""
    from analysis import provenance
    from analysis.measure import compare as engines
    from analysis.measure.results import run_signals
    model = None if scene_path is None else _model(scene_path)
    sig_l, sig_r, sig_p = (run_signals(d, model) for d in (lammps_dir, reference_dir, perturbed_dir))
    sum_l, sum_r = (json.loads(paths.summary_in(d).read_text()) for d in (lammps_dir, reference_dir))
    result = engines.compare(sig_l, sig_r, sig_p, sum_l, sum_r)
    result["provenance"] = provenance.record(*(paths.summary_in(d) for d in
                                               (lammps_dir, reference_dir, perturbed_dir)))
    write_json(out, result)
    return result


def _model(scene_path):
    from analysis.model import chain
    return chain.build(runner.load_scene(scene_path))


def compare_scene(scene_path, results) -> dict:
    """A scene's three runs in the results root compared: its comparison.json."""
    name = Path(scene_path).stem
    return compare(paths.run_dir(results, name, "lammps"),
                   paths.run_dir(results, name, "reference"),
                   paths.run_dir(results, name, "perturbed"), paths.comparison(results, name),
                   scene_path)


def scene_outputs(scene_path, results) -> dict:
    """What follows a scene's three runs, in one process: the comparison, then the figures."""
    name = Path(scene_path).stem
    result = compare_scene(scene_path, results)
    scene_figures(scene_path, results, paths.scene_figure(results, name, "forces", "png").parent,
                  paths.comparison(results, name))
    return result


def scene_figures(scene_path, results, out_dir, comparison=None) -> None:
    """Force stack and space-time map of one scene; comparison.json marks a chaotic horizon."""
    from analysis.measure.results import Results
    from analysis.plots import scene as figures
    runs = Results(results, scenes_dir=Path(scene_path).parent)
    horizon = None
    if comparison:
        record = json.loads(Path(comparison).read_text())
        horizon = record["predictability_horizon_s"] if record["chaotic"] else None
    figures.scene_figures(runs, Path(scene_path).stem, out_dir, horizon)


def summary_figures(name, results, out_dir, scenes_dir=paths.SCENES, scene_names=None) -> None:
    """One figure across scenes (a key of analysis.paper.figures.SUMMARY_FIGURES) of the given
    scenes, by default those of scenes_dir whose figures key lists it."""
    from analysis.measure.results import Results
    from analysis.paper import figures
    figures.summary_figure(Results(results, scenes_dir=scenes_dir), name, Path(out_dir) / name,
                           scene_names, scenes_dir)


def report(results, scene_names, figure_paths, out, scenes_dir=paths.SCENES,
           pages=()) -> None:
    """report.md at out, and beside it claims.json, report.rst (the HTML report's first page)
    and the HTML report's page of each section in pages (analysis.report.SECTIONS)."""
    from analysis.measure.results import Results
    from analysis.report import document
    root = Path(out).parent
    document.write(Results(results, scenes_dir), list(scene_names),
                   [Path(f) for f in figure_paths], Path(out), paths.claims(root),
                   paths.report_page(root), list(pages))


def claims_timestep(scene_names, out, scenes_dir=paths.SCENES) -> list[dict]:
    """Every claim on reference runs at its scenes' timesteps and at half of them
    (analysis.paper.claims_timestep), written to out (JSON)."""
    from analysis.paper import claims_timestep as check
    rows = check.sensitivity({n: runner.load_scene(paths.scene_file(n, scenes_dir)) for n in scene_names})
    write_json(out, rows)
    return rows


def ensembles(results, scene_names, config_path, out_dir, scenes_dir=paths.SCENES) -> dict:
    """The ensembles of the chaotic scenes (those whose reference and perturbed twin part
    before the run's end, analysis.measure.compare.predictability: known before LAMMPS has
    run) and of the scenes of the claims that use them (analysis.studies.ensembles.study):
    ensembles.json and the bands figure in out_dir."""
    from analysis.measure import compare
    from analysis.measure.results import Results
    from analysis.setup.schema import load_validated
    from analysis.studies.ensembles import figures, study
    config = load_validated(config_path, "ensembles.schema.json")
    runs = Results(results, scenes_dir)
    horizons = {n: compare.predictability(runs.signals(n, "reference"), runs.signals(n, "perturbed"))
                for n in scene_names}
    chaotic = {n for n, (_, is_chaotic) in horizons.items() if is_chaotic}
    scenes = {n: runner.load_scene(paths.scene_file(n, scenes_dir)) for n in scene_names}
    study.check_cost(scenes, study.ensemble_scenes(chaotic, set(scenes))[0], config,
                         config_path)
    record, bands = study.study(scenes, chaotic, config, lammps=runner.lammps_in_scratch)
    out_dir = Path(out_dir)
    write_json(out_dir / paths.ENSEMBLES_RECORD, record)
    figures.ensemble_bands(bands, list(record["scenes"]),
                           {n: horizons[n][0] for n in chaotic},
                           out_dir / paths.ENSEMBLES_FIGURE)
    return record


def disagreements(config_path, results, studies=None, scenes_dir=paths.SCENES) -> dict:
    """The disagreement studies (the registry analysis.studies.disagreements), all or those
    named: each study's result (JSON, with its wall-clock time and provenance) and figure (PNG
    and PDF) under results/disagreements/; returns each study's wall-clock time (s), also printed."""
    import time

    from analysis import progress, provenance
    from analysis.errors import InputError
    from analysis.studies.disagreements import STUDIES, module, study_scenes
    from analysis.studies.disagreements.common import load_config
    config = load_config(config_path, scenes_dir)
    names = list(studies or STUDIES)
    unknown = [n for n in names if n not in STUDIES]
    if unknown:
        raise InputError(config_path, "--studies", f"unknown study {', '.join(unknown)}",
                         f"choose from {', '.join(STUDIES)}")
    inputs = [config_path, paths.MATERIALS,
              *(paths.scene_file(s, scenes_dir) for s in study_scenes())]
    times, began = {}, time.perf_counter()
    for name in names:
        study = module(name)
        start = time.perf_counter()
        result = study.run(config[name], scenes_dir)
        times[name] = result["wall_clock_s"] = time.perf_counter() - start
        result["provenance"] = provenance.record(*inputs)
        write_json(paths.disagreement(results, name), result)
        study.figure(result, paths.disagreement(results, name, "png").with_suffix(""))
        progress.note(f"disagreements: {name}: {result['runs']} reference runs in "
                      f"{times[name]:.3g} s")
    progress.note(f"disagreements: {len(names)} studies in {time.perf_counter() - began:.3g} s "
                  "(with their figures)")
    return times


def design_job(config_path, loading: str, job: str, out, threads: int | None = None) -> dict:
    """One job of the design search (analysis.studies.design.space.jobs): out, the measures of its
    candidates."""
    from analysis import progress
    from analysis.errors import InputError
    from analysis.studies.design import search as design_search
    from analysis.studies.design import space as design
    config = design.load_config(config_path)
    names = design.jobs(config)
    design.check_loading(config, config_path, loading)
    if job not in names[loading]:
        raise InputError(config_path, "loadings", f"no job {loading}/{job} in this study",
                         f"use one of its jobs ({', '.join(names[loading][:3])}, ...)")
    record = design_search.run_job(config, loading, job, threads)
    write_json(out, record)
    rate = design_search.throughput([record])["evaluation"]
    progress.note(f"design: {loading}/{job}: {record['simulated']} candidates "
                  f"({record['chain_runs']} runs) in {record['wall_clock_s']:.3g} s"
                  + (f", {rate:.1f} candidates simulated per s" if rate else ""))
    return record


def design_rank(config_path, parts, out_dir) -> dict:
    """The design search's jobs merged into one ranking per loading; the best arrangements and
    the yardsticks written as scene files out_dir/scenes/<name>.yaml at the timestep the
    accuracy study recommends; out_dir/search.json (with provenance)."""
    from analysis import progress, provenance
    from analysis.errors import InputError
    from analysis.files import write_text
    from analysis.setup import scenes
    from analysis.studies.design import search as design_search
    from analysis.studies.design import space as design
    config = design.load_config(config_path)
    missing = [str(p) for p in parts if not Path(p).is_file()]
    if missing:
        raise InputError(missing[0], "--parts", "no such job file",
                         "run the study's design-job commands first (snakemake design does)")
    records = [json.loads(Path(p).read_text()) for p in parts]
    out_dir = Path(out_dir)
    search = {"config": str(config_path), "inventory": {
        config["stiff"].material.name: config["stiff"].count,
        config["soft"].material.name: config["soft"].count},
        "steel_on_the_wall": config["steel_on_the_wall"], "loadings": {}}
    for loading in config["loadings"]:
        merged = design_search.merge(config, loading, records)
        values = {r["rank"]: r for r in merged["ranking"]}
        merged["scenes"] = {}
        for name, (scene, rank) in design_search.written_scenes(config, loading, merged).items():
            row = values.get(rank)
            timestep = design_search.recommended(scene, config["timestep_tolerance"])
            written = scene.with_run(timestep=timestep["used_timestep_s"])
            path = out_dir / paths.DESIGN_SCENES / f"{name}.yaml"
            write_text(path, scenes.dump(written))
            merged["scenes"][name] = {
                "path": str(path), "rank": rank, "timestep": timestep,
                "reproduces_search": design_search.reproduces(config, loading, written.with_run(
                    timestep=scene.run.timestep), row)}
        search["loadings"][loading] = merged
        best = merged["ranking"][0]
        spread, rate = merged["annealing"]["spread"], merged["candidates_per_s"]["evaluation"]
        progress.note(f"design: {loading}: {merged['candidates']} candidates"
                      + (f" ({rate:.1f} simulated per s)" if rate else "")
                      + f"; best {best['arrangement']} wall peak {best['wall_peak_N']:.4g} N"
                      + (f"; starts ended {spread['lowest']:.4g}-{spread['highest']:.4g}, "
                         f"{merged['annealing']['near_best']['starts']} of "
                         f"{len(merged['annealing']['starts_best'])} within "
                         f"{merged['annealing']['near_best']['tolerance_rel']:.0%} of the best"
                         if spread else ""))
    search["provenance"] = provenance.record(config_path, paths.MATERIALS)
    write_json(out_dir / paths.DESIGN_SEARCH, search)
    return search


def design_ensemble(scene_path, config_path, loading: str, out) -> dict:
    """A written design scene's realisations under an ensemble loading in both engines
    (analysis.studies.design.results.ensemble): out."""
    from analysis.studies.design import results as design_results
    from analysis.studies.design import space as design
    config = design.load_config(config_path)
    design.check_loading(config, config_path, loading, ensemble=True)
    record = design_results.ensemble(config, loading, runner.load_scene(scene_path),
                                     runner.lammps_in_scratch)
    write_json(out, record)
    return record


def design(config_path, results, out_dir) -> dict:
    """The design study's verdict (analysis.studies.design.results): out_dir/ranking.csv, the
    best scenes in both engines against the yardsticks, out_dir/design.json and the figure
    of the best arrangement's space-time map beside the double container's."""
    import pandas as pd

    from analysis import progress, provenance
    from analysis.measure.results import Results
    from analysis.studies.design import figures
    from analysis.studies.design import results as design_results
    from analysis.studies.design import space as study
    config = study.load_config(config_path)
    out_dir = Path(out_dir)
    search = json.loads((out_dir / paths.DESIGN_SEARCH).read_text())
    runs = Results(results, scenes_dir=out_dir / paths.DESIGN_SCENES)
    # the realisations of this search's scenes under its ensemble loadings (not every file
    # the folder may hold from an earlier study)
    ensembles = {name: json.loads((out_dir / paths.DESIGN_ENSEMBLES / f"{name}.json").read_text())
                 for merged in search["loadings"].values() if merged["ensemble"]
                 for name in merged["scenes"]}
    gathered = design_results.gather(config, search, runs, ensembles)
    atomic_write(out_dir / paths.DESIGN_RANKING,
                 lambda tmp: pd.DataFrame(design_results.arrays_for_csv(gathered["rows"]))
                 .to_csv(tmp, index=False))
    record = {"search": search, **gathered, "ensembles": ensembles,
              "paragraph": design_results.paragraph(config, search, gathered),
              "provenance": provenance.record(config_path, paths.MATERIALS)}
    del record["rows"]
    write_json(out_dir / paths.DESIGN_RECORD, record)
    figures.design_space_time(runs, design_results.figure_scenes(config, search),
                              out_dir / paths.DESIGN_FIGURE)
    for line in record["paragraph"]:
        progress.note(f"design: {line}")
    return record


def calibrate(scene_path, target_wall_peak: float) -> tuple[float, float]:
    """The drop height (m) whose reference wall peak is target_wall_peak (N), and that peak."""
    from analysis.paper.calibration import calibrate_drop_height
    from analysis.setup import scenes
    return calibrate_drop_height(scenes.load(scene_path), target_wall_peak)


def calibrate_dissipation(target_ratio: float | None = None, scenes_dir=paths.SCENES):
    """The damping coefficient (1/(m s)) whose damped wall peak ratio of the calibration
    claim's scenes is target_ratio (default: the claim's experimental value), that ratio,
    the target, and the restitution of two-body collisions it implies."""
    from analysis.paper import calibration
    from analysis.setup import scenes
    from analysis.studies.dissipation import report as dissipation_report
    names, experimental = dissipation_report.calibration_target()
    target = experimental if target_ratio is None else target_ratio
    upper, lower = (scenes.load(paths.scene_file(s, scenes_dir)) for s in names)
    eta, ratio = calibration.calibrate_dissipation(upper, lower, target)
    return eta, ratio, target, calibration.restitution_table(lower, eta)


def accuracy_scene(scene_path, config_path, out_csv, out_json) -> None:
    """The accuracy study of one scene: its rows (csv) and converged answer (json)."""
    from analysis.studies.accuracy import study as accuracy_study
    table, converged = accuracy_study.study_scene(scene_path,
                                                  accuracy_study.load_config(config_path))
    atomic_write(out_csv, lambda p: table.to_csv(p, index=False, float_format="%.17g"))
    write_json(out_json, converged)


def accuracy(scene_names, config_path, results, costs_csv, out_dir) -> dict:
    """The study across scenes: accuracy.csv, converged.json, the error model and figures (with
    the cost against chain length measured by benchmarks/scale.py, costs_csv)."""
    import pandas as pd

    from analysis.measure import accuracy as errors
    from analysis.studies.accuracy import figures as accuracy_figures
    from analysis.studies.accuracy import study as accuracy_study
    config = accuracy_study.load_config(config_path)
    out = Path(out_dir)
    table = pd.concat([pd.read_csv(paths.accuracy_scene(results, s, "csv")) for s in scene_names],
                      ignore_index=True)
    converged = {s: json.loads(paths.accuracy_scene(results, s, "json").read_text())
                 for s in scene_names}
    model = errors.fit_error_model(table[(table["sweep"] == "timestep")
                                         & (table["status"] == "ok")])
    atomic_write(out / "accuracy.csv", lambda p: table.to_csv(p, index=False,
                                                               float_format="%.17g"))
    write_json(out / "converged.json", converged)
    write_json(out / "error_model.json", model)
    write_json(out / "study.json", config)  # the configuration the report describes
    accuracy_figures.write_all(table, config, pd.read_csv(costs_csv), out)
    return model
