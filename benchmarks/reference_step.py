"""Benchmark: time per integration step on the 33-body paper chain.

Prints ns per step of the reference integrator for the double container (32 beads +
striker, gravity, wall, magnet; the scene's own run), over repeated runs, and for comparison
LAMMPS' loop time per step on the same chain (its dumps at the scene's output interval
included). benchmarks/scale.py measures both engines in more detail.
Run: make benchmark  (or .venv/bin/python benchmarks/reference_step.py)."""

import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from analysis import paths  # noqa: E402
from analysis.engines import reference  # noqa: E402
from analysis.engines.lammps import dumps, render, run  # noqa: E402
from analysis.model import chain  # noqa: E402
from analysis.setup import scenes  # noqa: E402


def main(repeats: int = 7) -> None:
    scene = scenes.load(paths.scene_file("double_container_precompressed_solitary"))
    model = chain.build(scene)
    reference.simulate(model)  # load the compiled kernel from numba's cache (or compile it)
    per_step = []
    for _ in range(repeats):
        traj = reference.simulate(model)
        per_step.append(traj.wall_clock_s / traj.steps * 1e9)
    print(f"reference integrator, {model.n_bodies} bodies, {traj.steps} steps x {repeats} runs: "
          f"median {statistics.median(per_step):.1f} ns/step "
          f"(min {min(per_step):.1f}, max {max(per_step):.1f})")
    with tempfile.TemporaryDirectory() as workdir:
        render.render(model, workdir)
        run.run(workdir)
        loop = dumps.loop_time(Path(workdir) / paths.LAMMPS_LOG)
    print(f"LAMMPS, same chain and steps: {loop / traj.steps * 1e9:.0f} ns/step (loop time, dumps "
          f"included)")


if __name__ == "__main__":
    main()
