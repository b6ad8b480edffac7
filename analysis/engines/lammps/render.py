"""ChainModel -> LAMMPS input and data files (templates/chain.lmp.j2, chain.data.j2).

Templates are rendered by analysis.templating with StrictUndefined, so a context key the
template needs and this module does not give is an error. One atom type per body, with an
explicit pair_coeff per contact, E = 2k / (4/3 sqrt(R*)) and nu = 0 (hertz.modulus_for), so
every contact gets exactly the model's stiffness k.
"""

import math
from pathlib import Path

from analysis import paths, templating
from analysis.engines.lammps import WALL_FIX
from analysis.files import write_text
from analysis.model import hertz
from analysis.model.chain import ChainModel


def atom_id(body: int) -> int:
    """LAMMPS atom id of a body (ids start at 1)."""
    return body + 1


def _effect_context(effect) -> dict:
    """What an effect's block (templates/effects/) needs: its fields and its LAMMPS context."""
    return {"template": effect.template, **effect.__dict__, **effect.lammps_context(atom_id)}


def context(model: ChainModel) -> dict:
    """Everything chain.lmp.j2 and chain.data.j2 need, from the model alone."""
    scene, r = model.scene, model.radius
    names = ["striker"] + [f"bead {b}" for b in range(1, model.n_bodies)]
    contacts = []
    for c, k in enumerate(model.contact_stiffness):
        r_lammps = hertz.reduced_radius(r[c], r[c + 1])  # what LAMMPS takes from the radii
        contacts.append({"i": atom_id(c), "j": atom_id(c + 1), "stiffness": k,
                         "reduced_radius": r_lammps, "modulus": hertz.modulus_for(k, r_lammps),
                         "label": f"{names[c]} ({model.material[c]}) - {names[c + 1]} "
                                  f"({model.material[c + 1]})"})
    run = scene.run
    diameter = 2.0 * r
    bodies = [{"id": atom_id(i), "type": atom_id(i), "diameter": diameter[i],
               "density": model.mass[i] / (math.pi * diameter[i] ** 3 / 6.0),
               "z": model.position[i], "vz": model.velocity[i], "label": names[i]}
              for i in range(model.n_bodies)]
    width = 2.0 * r.max()
    return {
        "template": "chain.lmp.j2", "scene_name": scene.name, "scene_path": scene.path,
        "description": " ".join(scene.description.split()) or "(no description)",
        "data_file": paths.LAMMPS_DATA,
        "default_modulus": max(c["modulus"] for c in contacts),
        "contacts": contacts, "skin": 0.1 * width,
        "timestep": run.timestep, "steps": run.steps, "dump_every": run.steps_per_output,
        "time_scale": model.shortest_time_scale(),
        "effects": [_effect_context(e) for e in model.effects],
        "wall_fix": WALL_FIX if model.wall is not None else "",
        "atoms_dump": paths.ATOMS_DUMP, "contacts_dump": paths.CONTACTS_DUMP,
        "box": {"xlo": -width, "xhi": width, "ylo": -width, "yhi": width,
                "zlo": min(0.0, model.position.min()) - width,
                "zhi": model.position.max() + 10.0 * width},
        "bodies": bodies,
    }


def render(model: ChainModel, workdir: Path) -> Path:
    """Write the input and data files for the model into workdir; return the input's path."""
    workdir = Path(workdir)
    ctx = context(model)
    write_text(workdir / paths.LAMMPS_DATA, templating.render("chain.data.j2", ctx))
    write_text(workdir / paths.LAMMPS_INPUT, templating.render("chain.lmp.j2", ctx))
    return workdir / paths.LAMMPS_INPUT
