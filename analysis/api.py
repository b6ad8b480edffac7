"""The Python API: a scene in, one engine's checked run out; and the two sources of runs.

    from analysis.api import simulate
    run = simulate("inputs/scenes/double_container_solitary.yaml")   # reference engine
    run.summary["wall_peak_N"], run.warnings, run.model.n_beads, run.signals["wall_N"].max()
    simulate("my_scene.yaml", engine="lammps", timestep="auto", tolerance=1e-5)

``Results(root)`` reads a finished pipeline results folder back, ``MemoryRuns`` holds runs
made in memory; both are what analysis.paper.claims.evaluate and the figures take. For the
pieces: analysis.setup.scenes.load, analysis.model.chain.build, analysis.measure.observables,
and the run layer, analysis.runner.
"""

from analysis import runner
from analysis.measure.results import Results
from analysis.measure.runs import MemoryRuns, Run

__all__ = ["MemoryRuns", "Results", "Run", "simulate"]


def simulate(scene, engine: str = "reference", workdir=None, timestep=None, duration=None,
             tolerance: float | None = None, integrator: str = "verlet",
             max_hours: float = runner.MAX_HOURS,
             max_output_gb: float = runner.MAX_OUTPUT_GB) -> Run:
    """Run a scene (a path, or a Scene of analysis.setup.scenes) in one engine, in memory,
    through the same guards, health checks and warnings as the command line's simulate
    (analysis.runner.simulate). timestep: a time in s, "auto" (the largest the accuracy
    study's error model gives for the wall-peak tolerance, checked on the scene) or None
    (the scene's). The Run carries its summary: the wall peak over every step, the
    predictability horizon, the timestep's choice and the warnings.

    LAMMPS writes its files into workdir (a temporary folder, removed after, if None)."""
    return runner.simulate(scene, engine, workdir, timestep, duration, max_hours, integrator,
                           tolerance, max_output_gb=max_output_gb)
