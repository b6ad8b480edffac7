"""Run one scene in one engine and write its outputs (the body of ``simulate``)."""

import json
import os
import tempfile
from pathlib import Path

from analysis import model as chain_model
from analysis import observables, reference
from analysis.scene import Scene
from analysis.trajectory import Trajectory

ENGINES = ("reference", "lammps")


def run_engine(model: chain_model.ChainModel, engine: str, workdir: Path | None = None
               ) -> Trajectory:
    if engine == "reference":
        return reference.simulate(model)
    if engine == "lammps":
        from analysis import lammps
        return lammps.simulate(model, workdir)
    raise ValueError(f"unknown engine {engine!r}; choose one of {ENGINES}")


def _atomic_write(path: Path, write) -> None:
    """Write through a temporary file in the same folder, so no half-written file remains."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o644)  # mkstemp makes it private; outputs are ordinary files
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def simulate_to(scene: Scene, engine: str, out: Path) -> dict:
    """Simulate the scene and write out/signals.csv, out/summary.json, out/trajectory.npz."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    model = chain_model.build(scene)
    traj = run_engine(model, engine, out)
    table = observables.signals(model, traj)
    summary = observables.summary(model, traj, table)
    _atomic_write(out / "trajectory.npz", traj.save)
    _atomic_write(out / "signals.csv",
                  lambda p: table.to_csv(p, index=False, float_format="%.17g"))
    _atomic_write(out / "summary.json",
                  lambda p: Path(p).write_text(json.dumps(summary, indent=2) + "\n"))
    return summary
