"""Steps of a scene's run, each reading and writing files: what the CLI and the Snakefile call.

simulate_to = (integrate | render + run LAMMPS + parse) then write_signals.
"""

from pathlib import Path

from analysis import model as chain_model
from analysis import observables, reference
from analysis.files import atomic_write, write_json
from analysis.scene import Scene
from analysis.trajectory import ENGINES, Trajectory


def run_engine(model: chain_model.ChainModel, engine: str, workdir: Path) -> Trajectory:
    """Trajectory of the model in one engine; LAMMPS keeps its files in workdir."""
    if engine == "reference":
        return reference.simulate(model)
    if engine == "lammps":
        from analysis import lammps
        return lammps.simulate(model, workdir)
    raise ValueError(f"unknown engine {engine!r}; choose one of {ENGINES}")


def write_signals(model: chain_model.ChainModel, traj: Trajectory, out: Path) -> dict:
    """Write out/signals.csv and out/summary.json from a trajectory; return the summary."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    table = observables.signals(model, traj)
    summary = observables.summary(model, traj, table)
    atomic_write(out / "signals.csv",
                 lambda p: table.to_csv(p, index=False, float_format="%.17g"))
    write_json(out / "summary.json", summary)
    return summary


def save_trajectory(traj: Trajectory, path: Path) -> None:
    atomic_write(path, traj.save)


def simulate_to(scene: Scene, engine: str, out: Path) -> dict:
    """Simulate the scene; write out/trajectory.npz, out/signals.csv and out/summary.json
    (and, for LAMMPS, its input, data, log and dumps in out/run/)."""
    model = chain_model.build(scene)  # before any output exists: a bad scene leaves nothing
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    traj = run_engine(model, engine, out / "run")
    save_trajectory(traj, out / "trajectory.npz")
    return write_signals(model, traj, out)
