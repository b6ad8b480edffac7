"""What the paper's side measures: one engine's ``Run`` of a scene, and any ``RunSource``.

A run source answers ``model(scene)``, ``engines(scene)`` (the engines it has runs of),
``trajectory(scene, engine)`` and ``signals(scene, engine)``: a results folder
(analysis.measure.results.Results), a user's run folder (analysis.measure.results.RunFolders)
or runs held in memory (``MemoryRuns``), so claims and figures work on any.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

import numpy as np

from analysis.engines import ENGINES
from analysis.engines.trajectory import Trajectory
from analysis.measure import observables
from analysis.model.chain import ChainModel

if TYPE_CHECKING:
    import pandas as pd


class RunSource(Protocol):
    def model(self, scene: str) -> ChainModel: ...
    def engines(self, scene: str) -> list[str]: ...
    def trajectory(self, scene: str, engine: str) -> Trajectory: ...
    def signals(self, scene: str, engine: str) -> pd.DataFrame: ...


@dataclass(frozen=True)
class Run:
    """One engine's run of one scene; a checked run (analysis.runner) carries its summary
    (observables.summary, the predictability horizon, the timestep's choice, the warnings).
    A run reduced to its signals as it went keeps no trajectory (None)."""

    model: ChainModel
    trajectory: Trajectory | None
    signals: pd.DataFrame
    summary: dict | None = None

    @property
    def warnings(self) -> list[str]:
        return [] if self.summary is None else self.summary["warnings"]

    @property
    def time(self) -> np.ndarray:
        return self.signals["time_s"].to_numpy()

    def column(self, name: str) -> np.ndarray:
        return self.signals[name].to_numpy()


def run_of(source: RunSource, scene: str, engine: str) -> Run:
    return Run(source.model(scene), source.trajectory(scene, engine), source.signals(scene, engine))


@dataclass
class MemoryRuns:
    """Runs held in memory: add(model, trajectory[, run]) per scene and run (the run's name
    defaults to the trajectory's engine; give "perturbed" for a perturbed reference)."""

    models: dict[str, ChainModel] = field(default_factory=dict)
    trajectories: dict[tuple[str, str], Trajectory] = field(default_factory=dict)
    tables: dict[tuple[str, str], pd.DataFrame] = field(default_factory=dict)

    def add(self, model: ChainModel, traj: Trajectory, run: str | None = None) -> None:
        name, run = model.scene.name, run or traj.engine
        self.models[name] = model
        self.trajectories[name, run] = traj
        self.tables[name, run] = observables.signals(model, traj)

    def model(self, scene: str) -> ChainModel:
        return self.models[scene]

    def engines(self, scene: str) -> list[str]:
        return [e for e in ENGINES if (scene, e) in self.tables]

    def trajectory(self, scene: str, engine: str) -> Trajectory:
        return self.trajectories[scene, engine]

    def signals(self, scene: str, engine: str) -> pd.DataFrame:
        return self.tables[scene, engine]
