"""Benchmark: the timestep guard's limit against the timestep at which each paper scene's
result actually breaks down (reference integrator, no guard, over the scene's run).

Prints, per scene, the guard's accurate and stable limits and the wall peak's relative error
(against dt = 10 ns, same output interval of 10 us) at dt = 10 ns x 10 ... x 1000.
Run: .venv/bin/python benchmarks/timestep_breakdown.py"""

import math
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from analysis import paths  # noqa: E402
from analysis.engines import reference  # noqa: E402
from analysis.model import chain, limits  # noqa: E402
from analysis.setup import scenes  # noqa: E402
from analysis.setup.scenes import Run  # noqa: E402

FACTORS = [1, 10, 50, 100, 200, 250, 500, 1000]
BASE_DT, OUTPUT = 1e-8, 1e-5


def wall_peak(scene, dt):
    run = Run(duration=scene.run.duration, timestep=dt, output_interval=OUTPUT)
    model = chain.build(replace(scene, run=run))
    with np.errstate(all="ignore"):
        traj = reference.simulate(model)
        rise = traj.wall_force_N - traj.wall_force_N[0]
    return float(rise.max()) if np.isfinite(rise).all() else math.nan, model


def main():
    print("scene | accurate limit | stable limit | wall-peak error at dt = 10 ns x "
          + " ".join(map(str, FACTORS[1:])))
    for path in sorted(paths.SCENES.glob("*.yaml")):
        scene = scenes.load(path)
        exact, model = wall_peak(scene, BASE_DT)
        errors = []
        for factor in FACTORS[1:]:
            peak, _ = wall_peak(scene, BASE_DT * factor)
            errors.append("NaN" if math.isnan(peak) else f"{abs(peak - exact) / exact:.1e}")
        print(f"{path.stem} | {limits.accurate_timestep(model):.3g} s | "
              f"{limits.stable_timestep(model):.3g} s | {' '.join(errors)}")


if __name__ == "__main__":
    main()
