"""A finished results folder, read lazily: the RunSource of the report and the figures.

File names come from analysis.paths; runs are reference, perturbed and lammps. A run folder
holds summary.json and trajectory.npz (the pipeline's reference and LAMMPS runs), signals.csv
(the perturbed twin: its force signals only), or both (`simulate`); the signals of a folder
without signals.csv are computed from its trajectory (observables.signals: the same table,
to the last bit, as the one written when the run was made).
"""

import json
from functools import cache
from pathlib import Path

import pandas as pd

from analysis import paths
from analysis.engines.trajectory import Trajectory
from analysis.errors import InputError
from analysis.measure import observables
from analysis.model import chain
from analysis.model.chain import ChainModel
from analysis.setup import scenes


class Results:
    """Models, trajectories, signals, summaries and comparisons of a results folder.

    ``Results("results").signals("double_container_solitary", "lammps")`` is the signals
    table of that run; scenes are read from scenes_dir (inputs/scenes by default)."""

    def __init__(self, root="results", scenes_dir=paths.SCENES):
        self.root = Path(root)
        self.scenes_dir = Path(scenes_dir)

    @cache  # noqa: B019  (one Results per report: the cache lives as long as it)
    def model(self, scene: str) -> ChainModel:
        return chain.build(scenes.load(paths.scene_file(scene, self.scenes_dir)))

    @cache  # noqa: B019
    def trajectory(self, scene: str, run: str) -> Trajectory:
        return Trajectory.load(paths.trajectory(self.root, scene, run))

    @cache  # noqa: B019
    def signals(self, scene: str, run: str) -> pd.DataFrame:
        folder = paths.run_dir(self.root, scene, run)
        if paths.signals_in(folder).exists():
            return run_signals(folder)
        return observables.signals(self.model(scene), self.trajectory(scene, run))

    @cache  # noqa: B019
    def summary(self, scene: str, run: str) -> dict:
        return json.loads(paths.summary(self.root, scene, run).read_text())

    @cache  # noqa: B019
    def comparison(self, scene: str) -> dict:
        return json.loads(paths.comparison(self.root, scene).read_text())


def run_signals(folder, model: ChainModel | None = None) -> pd.DataFrame:
    """The signals table of a run folder: its signals.csv, else computed from its
    trajectory.npz (which needs the scene's model)."""
    folder = Path(folder)
    if paths.signals_in(folder).exists():
        return pd.read_csv(paths.signals_in(folder))
    if model is None:
        raise InputError(folder, "--scene", f"the run folder has no {paths.SIGNALS}",
                         f"give the scene file, to compute its signals from {paths.TRAJECTORY}")
    return observables.signals(model, Trajectory.load(paths.trajectory_in(folder)))
