"""The Python API: a scene file in, one engine's run out; and the two sources of runs.

    from analysis.api import simulate
    run = simulate("inputs/scenes/double_container_solitary.yaml")   # reference engine
    run.signals["wall_N"].max(), run.model.n_beads, run.trajectory.contact_force_N.shape

``Results(root)`` reads a finished pipeline results folder back, ``MemoryRuns`` holds runs
made in memory; both are what analysis.paper.claims.evaluate and the figures take. For the
pieces: analysis.setup.scenes.load, analysis.model.chain.build, analysis.measure.observables.
"""

import tempfile
from pathlib import Path

from analysis.measure import observables
from analysis.measure.runs import MemoryRuns, Run
from analysis.model import chain
from analysis.pipeline import steps
from analysis.pipeline.results import Results

__all__ = ["MemoryRuns", "Results", "Run", "simulate"]


def simulate(scene, engine: str = "reference", workdir=None, timestep=None, duration=None) -> Run:
    """Run a scene (a path, or a Scene of analysis.setup.scenes) in one engine, in memory.

    LAMMPS writes its files into workdir (a temporary folder, removed after, if None)."""
    if isinstance(scene, str | Path):
        scene = steps.load_scene(scene, timestep, duration)
    elif timestep is not None or duration is not None:
        scene = scene.with_run(timestep=timestep, duration=duration)
    model = chain.build(scene)
    if engine == "lammps" and workdir is None:
        with tempfile.TemporaryDirectory() as tmp:
            traj = steps.run_engine(model, engine, Path(tmp))
    else:
        traj = steps.run_engine(model, engine, workdir)
    return Run(model, traj, observables.signals(model, traj))
