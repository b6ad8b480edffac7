"""A finished results folder, read lazily: the RunSource of the report and the figures; and
a user's folder of one scene's runs (RunFolders: what `simulate` or `run` wrote), the
RunSource of `plot`.

File names come from analysis.paths; runs are reference, perturbed and lammps. A run folder
holds summary.json and trajectory.h5md (the pipeline's reference and LAMMPS runs), signals.csv
(the perturbed twin: its force signals only), or both (`simulate`); the signals of a folder
without signals.csv are computed from its trajectory (observables.signals: the same table,
to the last bit, as the one written when the run was made).
"""

import json
from functools import cache
from pathlib import Path

import pandas as pd

from analysis import paths, provenance
from analysis.engines import ENGINES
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

    def engines(self, scene: str) -> list[str]:
        return [e for e in ENGINES if paths.summary(self.root, scene, e).is_file()]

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
    trajectory.h5md (which needs the scene's model)."""
    folder = Path(folder)
    if paths.signals_in(folder).exists():
        return pd.read_csv(paths.signals_in(folder))
    if model is None:
        raise InputError(folder, "--scene", f"the run folder has no {paths.SIGNALS}",
                         f"give the scene file, to compute its signals from {paths.TRAJECTORY}")
    return observables.signals(model, Trajectory.load(paths.trajectory_in(folder)))


FOLDER_FIX = "give a folder written by simulate --out or run --out"


class RunFolders:
    """A user's folder of one scene's runs, read lazily: a run folder `simulate` wrote (one
    engine), or a folder of one run folder per engine (reference/, lammps/) beside
    comparison.json, as the run command writes it and the pipeline writes each scene's.
    Its scene is the file its summary's provenance names, or scene_path; refused (InputError)
    if that file is not the one the runs were made from (the figures place and name the beads
    by it). The scene arguments of the RunSource methods name that one scene."""

    def __init__(self, folder, scene_path=None):
        self.folder = Path(folder)
        self.folders = engine_folders(self.folder)
        self.summaries = {e: read_summary(f) for e, f in self.folders.items()}
        engine, first = next(iter(self.folders.items()))
        self.scene_path = recorded_scene(paths.summary_in(first), self.summaries[engine],
                                         scene_path)
        self._model = chain.build(scenes.load(self.scene_path))

    @property
    def scene(self) -> str:
        return self._model.scene.name

    def model(self, scene: str) -> ChainModel:
        return self._model

    def engines(self, scene: str) -> list[str]:
        return list(self.folders)

    @cache  # noqa: B019  (one RunFolders per command)
    def trajectory(self, scene: str, engine: str) -> Trajectory:
        return Trajectory.load(paths.trajectory_in(self.folders[engine]))

    @cache  # noqa: B019
    def signals(self, scene: str, engine: str) -> pd.DataFrame:
        return run_signals(self.folders[engine], self._model)

    def space_time_engine(self) -> str | None:
        """The engine whose space-time map to draw: LAMMPS', as the pipeline's, else the
        reference's; None if no run kept its trajectory (simulate --signals-only)."""
        return next((e for e in ("lammps", "reference") if e in self.folders
                     and paths.trajectory_in(self.folders[e]).is_file()), None)

    def horizon(self) -> float | None:
        """The predictability horizon (s) of a chaotic scene, None for a predictable one (or
        runs that do not record it): the comparison's, else the runs' summaries' (simulate
        records it: the last sample if the twin never departs)."""
        comparison = paths.comparison_in(self.folder)
        if comparison.is_file():
            record = json.loads(comparison.read_text())
            return record["predictability_horizon_s"] if record["chaotic"] else None
        found = [s["predictability_horizon_s"] for s in self.summaries.values()
                 if "predictability_horizon_s" in s]
        engine = next(iter(self.folders))
        end = float(self.signals(self.scene, engine)["time_s"].iloc[-1])
        return min(found) if found and min(found) < end else None


def engine_folders(folder: Path) -> dict[str, Path]:
    """engine -> run folder of a folder simulate wrote (its summary.json names its engine)
    or of a folder of engine folders (the run command's: its own summary.json names none)."""
    if not folder.is_dir():
        raise InputError(folder, "DIR", "is a file, not a folder" if folder.exists() else
                         "no such folder", FOLDER_FIX)
    if paths.summary_in(folder).is_file():
        engine = read_summary(folder).get("engine")
        if engine is not None:
            if engine not in ENGINES:
                raise InputError(paths.summary_in(folder), "engine", f"unknown engine "
                                 f"{engine!r}", f"{FOLDER_FIX} (engine: {' or '.join(ENGINES)})")
            return {engine: folder}
    found = {e: paths.engine_in(folder, e) for e in ENGINES
             if paths.summary_in(paths.engine_in(folder, e)).is_file()}
    if not found:
        raise InputError(folder, paths.SUMMARY, f"not a run folder: it holds no run's "
                         f"{paths.SUMMARY}, nor a {' or '.join(f'{e}/' for e in ENGINES)} "
                         "folder with one", FOLDER_FIX)
    return found


def read_summary(folder) -> dict:
    """A run folder's summary.json, which must name its scene."""
    path = paths.summary_in(folder)
    try:
        summary = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError(path, "(top level)", f"cannot be read as JSON ({exc})",
                         "run the command that wrote the folder again") from None
    if not isinstance(summary, dict) or not isinstance(summary.get("scene"), str):
        raise InputError(path, "scene", "the summary names no scene",
                         "run the command that wrote the folder again")
    return summary


def recorded_scene(summary_path: Path, summary: dict, scene_path=None) -> Path:
    """The scene file of a run: scene_path, else the one its summary's provenance names
    (the input named as the scene); refused if it is not the file the run was made from (its
    SHA-256 differs from the one recorded) or names another scene."""
    name = summary["scene"]
    inputs = summary.get("provenance", {}).get("inputs", {})
    recorded = next((p for p in inputs if Path(p).stem == name), None)
    if scene_path is None:
        if recorded is None or not Path(recorded).is_file():
            found = "names no scene file" if recorded is None else f"names {recorded}, gone"
            raise InputError(summary_path, "provenance.inputs", f"{found} for scene {name}",
                             f"give the scene file with --scene {name}.yaml")
        scene_path = recorded
    scene_path = Path(scene_path)
    if scene_path.stem != name:
        raise InputError(scene_path, "name", f"is the scene {scene_path.stem}, the run's is "
                         f"{name} ({summary_path})", "give the scene file the run was made from")
    if recorded is not None and scene_path.is_file() and \
            provenance.sha256(scene_path) != inputs[recorded]:
        raise InputError(scene_path, "(whole file)", f"has changed since the run (its SHA-256 "
                         f"differs from the one {summary_path} records)", "run it again, or "
                         "give the scene file the run was made from with --scene")
    return scene_path
