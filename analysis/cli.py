"""Command line: ``python -m analysis simulate SCENE --engine reference|lammps --out DIR``.

The other commands are the pipeline's steps, one per Snakemake rule. User mistakes (a bad
scene, a bad option) exit with status 2 and one line naming the file, the key and the fix;
an engine failure exits with status 1 and the engine's own error text.
"""

import argparse
import json
import sys
from pathlib import Path

from analysis import model as chain_model
from analysis import runner
from analysis import scene as scenes
from analysis.errors import EngineError, InputError
from analysis.trajectory import Trajectory


def _scene(args):
    scene = scenes.load(args.scene)
    if getattr(args, "timestep", None) or getattr(args, "duration", None):
        scene = scene.with_run(timestep=args.timestep, duration=args.duration)
    return scene


def _simulate(args) -> int:
    print(json.dumps(runner.simulate_to(_scene(args), args.engine, args.out)))
    return 0


def _integrate(args) -> int:
    from analysis import reference
    scene = _scene(args)
    if args.perturb:
        scene = scenes.with_striker_speed_scaled(scene, 1.0 + args.perturb)
    runner.save_trajectory(reference.simulate(chain_model.build(scene)), args.out)
    return 0


def _render(args) -> int:
    from analysis import lammps
    lammps.render(chain_model.build(_scene(args)), args.out)
    return 0


def _run_lammps(args) -> int:
    from analysis import lammps
    lammps.run(args.workdir)
    return 0


def _parse(args) -> int:
    from analysis import lammps
    traj = lammps.parse(chain_model.build(_scene(args)), args.workdir)
    runner.save_trajectory(traj, args.out)
    return 0


def _signals(args) -> int:
    summary = runner.write_signals(chain_model.build(_scene(args)), Trajectory.load(args.trajectory),
                                   args.out)
    print(json.dumps(summary))
    return 0


def _compare(args) -> int:
    from analysis import compare
    result = compare.compare_files(args.lammps, args.reference, args.perturbed, args.out)
    print(json.dumps({k: result[k] for k in ("scene", "wall_peak_N", "wall_peak_agrees")}))
    return 0


def _scene_figures(args) -> int:
    from analysis import figures
    from analysis.results import Results
    results = Results(args.results, scenes_dir=Path(args.scene).parent)
    name = Path(args.scene).stem
    out = Path(args.out_dir)
    horizon = None
    if args.comparison:
        comparison = json.loads(Path(args.comparison).read_text())
        horizon = comparison["predictability_horizon_s"] if comparison["chaotic"] else None
    figures.force_stack(results, name, out / "forces", horizon)
    figures.space_time(results, name, out / "space_time")
    return 0


def _summary_figures(args) -> int:
    from analysis import figures
    from analysis.results import Results
    results = Results(args.results, scenes_dir=args.scenes_dir)
    figures.soft_energy(results, Path(args.out_dir) / "soft_energy")
    figures.wall_forces(results, Path(args.out_dir) / "wall_forces")
    return 0


def _report(args) -> int:
    from analysis import report
    report.write(Path(args.results), args.scenes, [Path(f) for f in args.figures], args.out,
                 scenes_dir=args.scenes_dir)
    return 0


def _calibrate(args) -> int:
    from analysis.calibration import calibrate_drop_height
    height, peak = calibrate_drop_height(scenes.load(args.scene), args.target_wall_peak)
    print(f"drop_height: {height:.6g}  # m; wall_peak_N = {peak:.4f} (target "
          f"{args.target_wall_peak:g} N, reference engine)")
    return 0


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m analysis", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)

    def command(name, func, help, scene=True, run_options=False):
        c = sub.add_parser(name, help=help)
        if scene:
            c.add_argument("scene", help="inputs/scenes/<name>.yaml")
        if run_options:
            c.add_argument("--timestep", type=float, help="override run.timestep (s)")
            c.add_argument("--duration", type=float, help="override run.duration (s)")
        c.set_defaults(func=func)
        return c

    sim = command("simulate", _simulate, "run one scene in one engine, write signals and summary",
                  run_options=True)
    sim.add_argument("--engine", choices=runner.ENGINES, default="reference")
    sim.add_argument("--out", required=True, help="output folder")

    integ = command("integrate", _integrate, "reference integrator: scene -> trajectory.npz",
                    run_options=True)
    integ.add_argument("--out", required=True, help="trajectory .npz")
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
    fig = command("scene-figures", _scene_figures, "force stack and space-time map of a scene")
    fig.add_argument("--results", default="results")
    fig.add_argument("--out-dir", required=True)
    fig.add_argument("--comparison", help="comparison.json: marks a chaotic scene's horizon")
    summ = command("summary-figures", _summary_figures, "figures across scenes", scene=False)
    summ.add_argument("--results", default="results")
    summ.add_argument("--out-dir", required=True)
    summ.add_argument("--scenes-dir", default="inputs/scenes")
    rep = command("report", _report, "claims table and cross-code report", scene=False)
    rep.add_argument("--results", default="results")
    rep.add_argument("--scenes", nargs="+", required=True)
    rep.add_argument("--figures", nargs="*", default=[])
    rep.add_argument("--out", required=True)
    rep.add_argument("--scenes-dir", default="inputs/scenes")

    cal = command("calibrate", _calibrate, "find the drop height giving a target wall peak")
    cal.add_argument("--target-wall-peak", type=float, required=True, help="N")
    return p


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    try:
        return args.func(args)
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except EngineError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
