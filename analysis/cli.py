"""Command line: ``python -m analysis simulate SCENE --engine reference|lammps --out DIR``.

The other commands are the pipeline's steps, one per Snakemake rule, each a function of
analysis.pipeline.steps. User mistakes (a bad scene, a bad option) exit with status 2 and
one line naming the file, the key and the fix; an engine failure exits with status 1 and
the engine's own error text.
"""

import argparse
import json
import math
import os
import signal
import sys

from analysis import paths
from analysis.engines.trajectory import ENGINES, INTEGRATORS
from analysis.errors import EngineError, InputError, RunError
from analysis.pipeline import steps

DESCRIPTION = ("Granular containers (Daraio et al., PRL 96, 058002, 2006): simulate a scene in "
               "LAMMPS or the reference integrator, and the pipeline's steps. Exit status: 0 "
               "done, 1 an engine failed, 2 a mistake in the input (one line: file, key, fix), "
               "3 a run went wrong physically, 130 interrupted.")
RECORD_MODULES = "ANALYSIS_RECORD_MODULES"  # folder: each command writes the modules it imported


def _run(args) -> dict:
    return {"timestep": args.timestep, "duration": args.duration}


def _timestep(text: str) -> float | str:
    """--timestep of simulate: a time in s, or 'auto'."""
    if text == steps.AUTO:
        return text
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is neither a time in s nor 'auto'") from None


def _simulate(args):
    print(json.dumps(steps.simulate(args.scene, args.engine, args.out, max_hours=args.max_hours,
                                    integrator=args.integrator, tolerance=args.tolerance,
                                    signals_only=args.signals_only, **_run(args))))


def _reference_run(args):
    print(json.dumps(steps.reference_run(args.scene, args.out, twin_out=args.twin_out)))


def _lammps_run(args):
    print(json.dumps(steps.lammps_run(args.scene, args.out, args.results)))


def _integrate(args):
    steps.integrate(args.scene, args.out, perturb=args.perturb, integrator=args.integrator,
                    **_run(args))


def _render(args):
    steps.render(args.scene, args.out, **_run(args))


def _run_lammps(args):
    steps.run_lammps(args.workdir)


def _parse(args):
    steps.parse(args.scene, args.workdir, args.out, **_run(args))


def _signals(args):
    print(json.dumps(steps.signals(args.scene, args.trajectory, args.out, **_run(args))))


def _compare(args):
    result = steps.compare(args.lammps, args.reference, args.perturbed, args.out)
    print(json.dumps({k: result[k] for k in ("scene", "wall_peak_N", "wall_peak_agrees")}))


def _scene_outputs(args):
    result = steps.scene_outputs(args.scene, args.results)
    print(json.dumps({k: result[k] for k in ("scene", "wall_peak_N", "wall_peak_agrees")}))


def _scene_figures(args):
    steps.scene_figures(args.scene, args.results, args.out_dir, args.comparison)


def _summary_figures(args):
    steps.summary_figures(args.figure, args.results, args.out_dir, args.scenes_dir, args.scenes)


def _report(args):
    steps.report(args.results, args.scenes, args.figures, args.out, args.scenes_dir)


def _accuracy_scene(args):
    steps.accuracy_scene(args.scene, args.config, args.out_csv, args.out_json)


def _accuracy(args):
    print(json.dumps(steps.accuracy(args.scenes, args.config, args.results, args.costs,
                                    args.out_dir)))


def _calibrate(args):
    if not (math.isfinite(args.target_wall_peak) and args.target_wall_peak > 0):
        raise InputError(args.scene, "--target-wall-peak", f"{args.target_wall_peak!r} is not a "
                         "positive finite force", "give the target wall peak in N, e.g. 20")
    height, peak = steps.calibrate(args.scene, args.target_wall_peak)
    print(f"drop_height: {height:.6g}  # m; wall_peak_N = {peak:.4f} (target "
          f"{args.target_wall_peak:g} N, reference engine)")


class _Parser(argparse.ArgumentParser):
    """argparse with the project's one-line errors (argparse prints usage and a second line)."""

    def error(self, message):
        self.exit(2, f"error: {self.prog}: {message}; fix: see {self.prog} --help\n")


def parser() -> argparse.ArgumentParser:
    p = _Parser(prog="python -m analysis", description=DESCRIPTION)
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def command(name, func, help, scene=True, run_options=False, auto=False):
        c = sub.add_parser(name, help=help)
        if scene:
            c.add_argument("scene", help="inputs/scenes/<name>.yaml")
        if run_options and auto:
            c.add_argument("--timestep", type=_timestep,
                           help="override run.timestep (s), or 'auto': the largest timestep the "
                                "accuracy study's error model predicts to meet --tolerance")
        elif run_options:
            c.add_argument("--timestep", type=float, help="override run.timestep (s)")
        if run_options:
            c.add_argument("--duration", type=float, help="override run.duration (s)")
        c.set_defaults(func=func)
        return c

    sim = command("simulate", _simulate, "run one scene in one engine, write signals and summary",
                  run_options=True, auto=True)
    sim.add_argument("--engine", choices=ENGINES, default="reference")
    sim.add_argument("--integrator", choices=INTEGRATORS, default="verlet",
                     help="time integrator (LAMMPS: verlet only)")
    sim.add_argument("--out", required=True, help="output folder")
    sim.add_argument("--tolerance", type=float,
                     help="with --timestep auto: the wall peak's relative error to meet "
                          f"(default {steps.TOLERANCE:g})")
    sim.add_argument("--signals-only", action="store_true",
                     help="reference: keep the signals and summary, not the trajectory (memory "
                          "follows the output, not the chain's length)")
    sim.add_argument("--max-hours", type=float, default=steps.MAX_HOURS,
                     help="refuse a run estimated to take longer (h)")

    ref = command("reference-run", _reference_run, "the pipeline's reference run: trajectory, "
                  "signals and summary in one folder")
    ref.add_argument("--out", required=True, help="run folder")
    ref.add_argument("--twin-out", help="also write the twin run with the striker's speed "
                     "perturbed (the predictability check) into this run folder")
    lmp = command("lammps-run", _lammps_run, "the pipeline's LAMMPS run: render, run lmp, "
                  "parse, signals, in one folder")
    lmp.add_argument("--out", required=True, help="run folder")
    lmp.add_argument("--results", help="also write the scene's comparison and figures, from "
                     "its reference runs under this results root")
    integ = command("integrate", _integrate, "reference integrator: scene -> trajectory.npz",
                    run_options=True)
    integ.add_argument("--out", required=True, help="trajectory .npz")
    integ.add_argument("--integrator", choices=INTEGRATORS, default="verlet")
    integ.add_argument("--perturb", type=float, default=0.0,
                       help="scale the striker's speed by 1 + PERTURB (predictability check)")
    command("render", _render, "write the LAMMPS input and data files",
            run_options=True).add_argument("--out", required=True, help="LAMMPS work folder")
    command("run-lammps", _run_lammps, "run lmp in a rendered work folder",
            scene=False).add_argument("workdir")
    parse = command("parse", _parse, "LAMMPS dumps -> trajectory.npz", run_options=True)
    parse.add_argument("workdir")
    parse.add_argument("--out", required=True, help="trajectory .npz")
    sig = command("signals", _signals, "trajectory.npz -> signals.csv and summary.json",
                  run_options=True)
    sig.add_argument("trajectory")
    sig.add_argument("--out", required=True, help="output folder")
    cmp = command("compare", _compare, "LAMMPS against reference signals", scene=False)
    cmp.add_argument("--lammps", required=True)
    cmp.add_argument("--reference", required=True)
    cmp.add_argument("--perturbed", required=True, help="reference run with a perturbed striker")
    cmp.add_argument("--out", required=True, help="comparison .json")
    outs = command("scene-outputs", _scene_outputs, "a scene's comparison and figures, from its "
                   "three run folders")
    outs.add_argument("--results", default="results")
    fig = command("scene-figures", _scene_figures, "force stack and space-time map of a scene")
    fig.add_argument("--results", default="results")
    fig.add_argument("--out-dir", required=True)
    fig.add_argument("--comparison", help="comparison.json: marks a chaotic scene's horizon")
    summ = command("summary-figures", _summary_figures, "one figure across scenes", scene=False)
    summ.add_argument("figure", help="a key of analysis.paper.figures.SUMMARY_FIGURES")
    summ.add_argument("--results", default="results")
    summ.add_argument("--out-dir", required=True)
    summ.add_argument("--scenes-dir", default=str(paths.SCENES))
    summ.add_argument("--scenes", nargs="+", help="scene names (default: the scenes of "
                      "--scenes-dir whose figures key lists the figure)")
    rep = command("report", _report, "claims table and cross-code report", scene=False)
    rep.add_argument("--results", default="results")
    rep.add_argument("--scenes", nargs="+", required=True)
    rep.add_argument("--figures", nargs="*", default=[])
    rep.add_argument("--out", required=True)
    rep.add_argument("--scenes-dir", default=str(paths.SCENES))

    acc = command("accuracy-scene", _accuracy_scene,
                  "accuracy study of one scene: its runs against the converged answer")
    acc.add_argument("--config", default=str(paths.ACCURACY_STUDY))
    acc.add_argument("--out-csv", required=True)
    acc.add_argument("--out-json", required=True)
    accs = command("accuracy", _accuracy, "accuracy study across scenes: table, error model, "
                   "figures", scene=False)
    accs.add_argument("--scenes", nargs="+", required=True)
    accs.add_argument("--config", default=str(paths.ACCURACY_STUDY))
    accs.add_argument("--results", default="results")
    accs.add_argument("--costs", required=True, help="benchmarks/scale.py --out CSV")
    accs.add_argument("--out-dir", required=True)

    cal = command("calibrate", _calibrate, "find the drop height giving a target wall peak")
    cal.add_argument("--target-wall-peak", type=float, required=True, help="N")
    return p


def _record_modules(command: str) -> None:
    """With ANALYSIS_RECORD_MODULES set, write the project modules this process imported
    (the pipeline tests compare them with each rule's code inputs)."""
    folder = os.environ.get(RECORD_MODULES)
    if folder:
        os.makedirs(folder, exist_ok=True)
        loaded = sorted(m for m in sys.modules if m == "analysis" or m.startswith("analysis."))
        with open(os.path.join(folder, f"{command}-{os.getpid()}.json"), "w") as fh:
            json.dump({"step": command.replace("-", "_"), "modules": loaded}, fh)


def _terminate(signum, frame):
    raise KeyboardInterrupt  # so SIGTERM, like Ctrl-C, unwinds: staged outputs removed, lmp ended


def main(argv=None) -> int:
    """Exit status: 0 done, 1 an engine failed, 2 a user mistake, 3 a run went wrong
    physically (its result is not trustworthy), 130 interrupted."""
    args = parser().parse_args(argv)
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        args.func(args)
        return 0
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except EngineError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except RunError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        print("error: interrupted; nothing was written", file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGTERM, previous)
        _record_modules(args.command)
