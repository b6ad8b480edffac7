"""Command line: ``python -m analysis simulate SCENE --engine reference|lammps --out DIR``.

User mistakes (a bad scene, a bad option) exit with status 2 and one line naming the file,
the key and the fix; an engine failure exits with status 1 and the engine's own error text.
"""

import argparse
import json
import sys

from analysis import scene as scenes
from analysis.errors import EngineError, InputError
from analysis.runner import ENGINES, simulate_to


def _simulate(args) -> int:
    scene = scenes.load(args.scene)
    if args.timestep or args.duration:
        scene = scene.with_run(timestep=args.timestep, duration=args.duration)
    summary = simulate_to(scene, args.engine, args.out)
    print(json.dumps(summary))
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

    sim = sub.add_parser("simulate", help="run one scene in one engine")
    sim.add_argument("scene", help="inputs/scenes/<name>.yaml")
    sim.add_argument("--engine", choices=ENGINES, default="reference")
    sim.add_argument("--out", required=True, help="output folder")
    sim.add_argument("--timestep", type=float, help="override run.timestep (s)")
    sim.add_argument("--duration", type=float, help="override run.duration (s)")
    sim.set_defaults(func=_simulate)

    cal = sub.add_parser("calibrate", help="find the drop height giving a target wall peak")
    cal.add_argument("scene")
    cal.add_argument("--target-wall-peak", type=float, required=True, help="N")
    cal.set_defaults(func=_calibrate)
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
