"""Access to a finished run's files under results/: one place that knows the layout.

results/<scene>/<engine>/trajectory.npz, signals.csv, summary.json (engine: reference, lammps)
results/<scene>/comparison.json, results/<scene>/figures/..., results/figures/...,
results/report.md
"""

import json
from functools import cache
from pathlib import Path

import pandas as pd

from analysis import model as chain_model
from analysis import scene as scenes
from analysis.inputs import REPO
from analysis.trajectory import Trajectory

SCENES_DIR = REPO / "inputs" / "scenes"


def run_dir(results: Path, scene: str, engine: str) -> Path:
    return Path(results) / scene / engine


class Results:
    """Lazily loaded models, trajectories, signals and summaries of a results folder."""

    def __init__(self, root: Path, scenes_dir: Path = SCENES_DIR):
        self.root = Path(root)
        self.scenes_dir = Path(scenes_dir)

    @cache  # noqa: B019  (one Results per report: the cache lives as long as it)
    def model(self, scene: str) -> chain_model.ChainModel:
        return chain_model.build(scenes.load(self.scenes_dir / f"{scene}.yaml"))

    @cache  # noqa: B019
    def trajectory(self, scene: str, engine: str) -> Trajectory:
        return Trajectory.load(run_dir(self.root, scene, engine) / "trajectory.npz")

    @cache  # noqa: B019
    def signals(self, scene: str, engine: str) -> pd.DataFrame:
        return pd.read_csv(run_dir(self.root, scene, engine) / "signals.csv")

    @cache  # noqa: B019
    def comparison(self, scene: str) -> dict:
        return json.loads((self.root / scene / "comparison.json").read_text())
