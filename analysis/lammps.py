"""The LAMMPS engine: ChainModel -> input and data files -> lmp run -> dumps -> Trajectory.

Templates live in templates/ and are rendered by analysis.templating with StrictUndefined,
so a context key the template needs and this module does not give is an error. LAMMPS runs
as the ``lmp`` executable of the pip wheel (lammps[mpi]) in the same environment as Python,
which sets up its own MPICH library path. Its log stays beside the outputs.
"""

import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

from analysis import dumps, hertz, templating
from analysis.effects import AddedForce, Wall
from analysis.errors import EngineError
from analysis.model import ChainModel
from analysis.trajectory import Trajectory

INPUT_FILE, DATA_FILE, LOG_FILE = "in.lammps", "chain.data", "log.lammps"
ATOMS_DUMP, CONTACTS_DUMP = "atoms.dump", "contacts.dump"


def _modulus_for(stiffness: float, reduced_radius: float) -> float:
    """E to pass LAMMPS with nu = 0 (it then uses E* = E/2) so 4/3 E* sqrt(R*) = k."""
    return 2.0 * stiffness / (4.0 / 3.0 * math.sqrt(reduced_radius))


def _effect_context(effect, model: ChainModel) -> dict:
    """What an effect's block (templates/effects/) needs: the effect's own fields, plus the
    LAMMPS atom ids (body index + 1) and, for the wall, the modulus that reproduces its k."""
    context = {"template": effect.template, **effect.__dict__}
    if isinstance(effect, Wall):
        context.update(atom_id=model.n_bodies,
                       modulus=_modulus_for(effect.stiffness, effect.reduced_radius))
    elif isinstance(effect, AddedForce):
        context.update(atom_ids=[b + 1 for b in effect.bodies])
    return context


def context(model: ChainModel) -> dict:
    """Everything chain.lmp.j2 and chain.data.j2 need, from the model alone."""
    scene, r = model.scene, model.radius
    names = ["striker"] + [f"bead {b}" for b in range(1, model.n_bodies)]
    contacts = []
    for c, k in enumerate(model.contact_stiffness):
        r_lammps = hertz.reduced_radius(r[c], r[c + 1])  # what LAMMPS takes from the radii
        contacts.append({"i": c + 1, "j": c + 2, "stiffness": k,
                         "reduced_radius": r_lammps, "modulus": _modulus_for(k, r_lammps),
                         "label": f"{names[c]} ({model.material[c]}) - {names[c + 1]} "
                                  f"({model.material[c + 1]})"})
    run = scene.run
    diameter = 2.0 * r
    bodies = [{"id": i + 1, "type": i + 1, "diameter": diameter[i],
               "density": model.mass[i] / (math.pi * diameter[i] ** 3 / 6.0),
               "z": model.position[i], "vz": model.velocity[i], "label": names[i]}
              for i in range(model.n_bodies)]
    width = 2.0 * r.max()
    wall = model.wall
    return {
        "template": "chain.lmp.j2", "scene_name": scene.name, "scene_path": scene.path,
        "description": " ".join(scene.description.split()) or "(no description)",
        "data_file": DATA_FILE,
        "default_modulus": max(c["modulus"] for c in contacts),
        "contacts": contacts, "skin": 0.1 * width,
        "timestep": run.timestep, "steps": run.steps, "dump_every": run.steps_per_output,
        "time_scale": model.shortest_time_scale(),
        "effects": [_effect_context(e, model) for e in model.effects],
        "wall_fix": dumps.WALL_FIX if wall is not None else "",
        "atoms_dump": ATOMS_DUMP, "contacts_dump": CONTACTS_DUMP,
        "box": {"xlo": -width, "xhi": width, "ylo": -width, "yhi": width,
                "zlo": min(0.0, model.position.min()) - width,
                "zhi": model.position.max() + 10.0 * width},
        "bodies": bodies,
    }


def render(model: ChainModel, workdir: Path) -> Path:
    """Write in.lammps and chain.data for the model into workdir; return the input's path."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    ctx = context(model)
    (workdir / DATA_FILE).write_text(templating.render("chain.data.j2", ctx))
    (workdir / INPUT_FILE).write_text(templating.render("chain.lmp.j2", ctx))
    return workdir / INPUT_FILE


def executable() -> str:
    """The lmp of this environment's lammps wheel (beside python), else lmp on PATH."""
    beside = Path(sys.executable).parent / "lmp"
    found = str(beside) if beside.exists() else shutil.which("lmp")
    if not found:
        raise EngineError("LAMMPS executable 'lmp' not found beside the Python interpreter or "
                          "on PATH; fix: run 'make test' to build .venv/ with lammps[mpi]")
    return found


def _lammps_error(log_text: str, stderr: str) -> str:
    lines = [ln.strip() for ln in (log_text + "\n" + stderr).splitlines() if "ERROR" in ln]
    return lines[0] if lines else (stderr.strip().splitlines() or ["(no error text)"])[-1]


def loop_time(log_path: Path) -> float:
    """The 'Loop time' of the run (s) that LAMMPS wrote in its log: integration and dumps."""
    loop = re.search(r"Loop time of ([0-9.eE+-]+)", Path(log_path).read_text())
    if loop is None:
        raise EngineError(f"LAMMPS finished without a 'Loop time' line in {log_path}")
    return float(loop.group(1))


def run(workdir: Path) -> None:
    """Run lmp on workdir/in.lammps; a failure raises EngineError with LAMMPS' ERROR line."""
    workdir = Path(workdir)
    cmd = [executable(), "-in", INPUT_FILE, "-log", LOG_FILE, "-screen", "none", "-nocite"]
    proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True)
    log_path = workdir / LOG_FILE
    log_text = log_path.read_text() if log_path.exists() else ""
    if proc.returncode != 0 or "ERROR" in log_text:
        raise EngineError(f"LAMMPS failed on {workdir / INPUT_FILE} (exit {proc.returncode}): "
                          f"{_lammps_error(log_text, proc.stderr)}; log: {log_path}")


def parse(model: ChainModel, workdir: Path) -> Trajectory:
    """The Trajectory of a finished run in workdir; wall_clock_s is LAMMPS' own Loop time."""
    workdir = Path(workdir)
    return dumps.read(model, workdir / ATOMS_DUMP, workdir / CONTACTS_DUMP,
                      wall_clock_s=loop_time(workdir / LOG_FILE))


def simulate(model: ChainModel, workdir: Path) -> Trajectory:
    """Render, run and parse; the LAMMPS files stay in workdir."""
    render(model, workdir)
    run(workdir)
    return parse(model, workdir)
