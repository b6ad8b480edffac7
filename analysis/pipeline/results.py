"""A finished results folder, read lazily: the RunSource of the report and the figures.

File names come from analysis.paths; runs are reference, perturbed and lammps.
"""

import json
from functools import cache
from pathlib import Path

import pandas as pd

from analysis import paths
from analysis.engines.trajectory import Trajectory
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
        return pd.read_csv(paths.signals(self.root, scene, run))

    @cache  # noqa: B019
    def summary(self, scene: str, run: str) -> dict:
        return json.loads(paths.summary(self.root, scene, run).read_text())

    @cache  # noqa: B019
    def comparison(self, scene: str) -> dict:
        return json.loads(paths.comparison(self.root, scene).read_text())
