"""Benchmark: time per integration step of the reference integrator on the 33-body paper chain.

Prints ns per step for the double container (32 beads + striker, gravity, wall, magnet).
Run: make benchmark  (or .venv/bin/python benchmarks/reference_step.py)."""

import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from analysis import model as chain_model  # noqa: E402
from analysis import reference  # noqa: E402
from analysis import scene as scenes  # noqa: E402
from analysis.inputs import REPO  # noqa: E402


def main(repeats: int = 7) -> None:
    scene = scenes.load(REPO / "inputs/scenes/double_container_precompressed_solitary.yaml")
    model = chain_model.build(scene)
    reference.simulate(model)  # load the compiled kernel from numba's cache (or compile it)
    per_step = []
    for _ in range(repeats):
        traj = reference.simulate(model)
        per_step.append(traj.wall_clock_s / traj.steps * 1e9)
    print(f"reference integrator, {model.n_bodies} bodies, {traj.steps} steps x {repeats} runs: "
          f"median {statistics.median(per_step):.1f} ns/step "
          f"(min {min(per_step):.1f}, max {max(per_step):.1f})")


if __name__ == "__main__":
    main()
