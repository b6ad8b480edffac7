"""The steps of the pipeline, each reading and writing files: what the CLI and the Snakefile
call, one function per command.

    simulate  = (integrate | render + run_lammps + parse) then signals, into one folder
    integrate : scene -> reference trajectory.npz (optionally with the striker perturbed)
    render    : scene -> LAMMPS input and data;  run_lammps: lmp in the work folder
    parse     : LAMMPS dumps -> trajectory.npz;  signals: trajectory -> signals.csv, summary.json
    compare   : three run folders -> comparison.json
    scene_figures, summary_figures, report, calibrate

Each step imports what it uses inside its body: a step costs only its own imports at
start-up, and analysis.pipeline.dependencies reads those imports to give each Snakemake
rule exactly the code it depends on.
"""

import json
from pathlib import Path

from analysis import paths
from analysis.files import atomic_write, write_json


def load_scene(scene_path, timestep: float | None = None, duration: float | None = None):
    """The scene of a file, with the run's timestep or duration overridden if given."""
    from analysis.setup import scenes
    scene = scenes.load(scene_path)
    if timestep is not None or duration is not None:
        scene = scene.with_run(timestep=timestep, duration=duration)
    return scene


def run_engine(model, engine: str, workdir=None):
    """Trajectory of the model in one engine; LAMMPS keeps its files in workdir (required)."""
    from analysis.engines.trajectory import ENGINES
    if engine == "reference":
        from analysis.engines import reference
        return reference.simulate(model)
    if engine == "lammps":
        from analysis.engines.lammps import dumps, render, run
        render.render(model, workdir)
        run.run(workdir)
        return dumps.parse(model, workdir)
    raise ValueError(f"unknown engine {engine!r}; choose one of {ENGINES}")


def save_trajectory(traj, path) -> None:
    atomic_write(path, traj.save)


def write_signals(model, traj, out) -> dict:
    """Write out/signals.csv and out/summary.json from a trajectory; return the summary."""
    from analysis.measure import observables
    table = observables.signals(model, traj)
    summary = observables.summary(model, traj, table)
    atomic_write(Path(out) / "signals.csv",
                 lambda p: table.to_csv(p, index=False, float_format="%.17g"))
    write_json(Path(out) / "summary.json", summary)
    return summary


def simulate(scene_path, engine: str, out, timestep=None, duration=None) -> dict:
    """Simulate the scene; write out/trajectory.npz, out/signals.csv and out/summary.json
    (and, for LAMMPS, its input, data, log and dumps in out/run/)."""
    from analysis.model import chain
    model = chain.build(load_scene(scene_path, timestep, duration))  # a bad scene leaves nothing
    out = Path(out)
    traj = run_engine(model, engine, out / "run")
    save_trajectory(traj, out / "trajectory.npz")
    return write_signals(model, traj, out)


def integrate(scene_path, out, perturb: float = 0.0, timestep=None, duration=None) -> None:
    """The reference trajectory; perturb scales the striker's speed by 1 + perturb."""
    from analysis.engines import reference
    from analysis.model import chain
    from analysis.setup import scenes
    scene = load_scene(scene_path, timestep, duration)
    if perturb:
        scene = scenes.with_striker_speed_scaled(scene, 1.0 + perturb)
    save_trajectory(reference.simulate(chain.build(scene)), out)


def render(scene_path, out, timestep=None, duration=None) -> None:
    from analysis.engines.lammps import render as lammps_input
    from analysis.model import chain
    lammps_input.render(chain.build(load_scene(scene_path, timestep, duration)), out)


def run_lammps(workdir) -> None:
    from analysis.engines.lammps import run
    run.run(workdir)


def parse(scene_path, workdir, out, timestep=None, duration=None) -> None:
    from analysis.engines.lammps import dumps
    from analysis.model import chain
    save_trajectory(dumps.parse(chain.build(load_scene(scene_path, timestep, duration)), workdir),
                    out)


def signals(scene_path, trajectory, out, timestep=None, duration=None) -> dict:
    from analysis.engines.trajectory import Trajectory
    from analysis.model import chain
    return write_signals(chain.build(load_scene(scene_path, timestep, duration)),
                         Trajectory.load(trajectory), out)


def _read_run(folder):
    import pandas as pd
    folder = Path(folder)
    return pd.read_csv(folder / "signals.csv"), json.loads((folder / "summary.json").read_text())


def compare(lammps_dir, reference_dir, perturbed_dir, out) -> dict:
    """Compare three run folders (signals.csv, summary.json); write the comparison to out."""
    from analysis.measure import compare as engines
    (sig_l, sum_l), (sig_r, sum_r) = _read_run(lammps_dir), _read_run(reference_dir)
    sig_p, _ = _read_run(perturbed_dir)
    result = engines.compare(sig_l, sig_r, sig_p, sum_l, sum_r)
    write_json(out, result)
    return result


def scene_figures(scene_path, results, out_dir, comparison=None) -> None:
    """Force stack and space-time map of one scene; comparison.json marks a chaotic horizon."""
    from analysis.paper import figures
    from analysis.pipeline.results import Results
    runs = Results(results, scenes_dir=Path(scene_path).parent)
    name = Path(scene_path).stem
    horizon = None
    if comparison:
        record = json.loads(Path(comparison).read_text())
        horizon = record["predictability_horizon_s"] if record["chaotic"] else None
    figures.force_stack(runs, name, Path(out_dir) / "forces", horizon)
    figures.space_time(runs, name, Path(out_dir) / "space_time")


def summary_figures(name, results, out_dir, scenes_dir=paths.SCENES) -> None:
    """One figure across scenes (a key of analysis.paper.figures.SUMMARY_FIGURES)."""
    from analysis.paper import figures
    from analysis.pipeline.results import Results
    figures.summary_figure(Results(results, scenes_dir=scenes_dir), name, Path(out_dir) / name)


def report(results, scene_names, figure_paths, out, scenes_dir=paths.SCENES) -> None:
    """report.md at out and claims.json beside it."""
    from analysis.paper import report as paper_report
    from analysis.pipeline.results import Results
    paper_report.write(Results(results, scenes_dir), list(scene_names), [Path(f) for f in figure_paths],
                 Path(out), paths.claims(Path(out).parent))


def calibrate(scene_path, target_wall_peak: float) -> tuple[float, float]:
    """The drop height (m) whose reference wall peak is target_wall_peak (N), and that peak."""
    from analysis.paper.calibration import calibrate_drop_height
    from analysis.setup import scenes
    return calibrate_drop_height(scenes.load(scene_path), target_wall_peak)
