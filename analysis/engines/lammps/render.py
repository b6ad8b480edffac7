"""ChainModel -> LAMMPS input and data files (templates/chain.lmp.j2, chain.data.j2).

Templates are rendered by analysis.templating with StrictUndefined, so a context key the
template needs and this module does not give is an error.

Atom types are contact laws, not bodies: LAMMPS keeps per-type-pair tables, which with one
type per body grow as N^2 (4.5 GB at 10 000 beads). A body's type is its role, material and
radius (the striker always has its own type: its tip radius is not what LAMMPS derives from
the radii); masses and radii stay per atom (density and diameter in the data file). Each
type pair that touches gets one pair_coeff with E = 2k / (4/3 sqrt(R*)) and nu = 0
(hertz.modulus_for), so every contact gets exactly the model's stiffness k. Should two
contacts of one type pair need different moduli, ``atom_types`` gives one of the bodies a
new type of the same law, so the rule holds for any model, not only the paper's chains.
"""

import math
from pathlib import Path
from typing import NamedTuple

from analysis import paths, templating
from analysis.engines.lammps import WALL_FIX, WALL_MAX_TAG, Series, atom_id, installation
from analysis.errors import EngineError
from analysis.files import write_text
from analysis.model import hertz
from analysis.model.chain import ChainModel

# Neighbour lists, in units of the largest body diameter. Binned lists cost O(N) (nsq costs
# O(N^2)). A bin of one neighbour cutoff (LAMMPS' default is half of it) gives a 100 000-bead
# column (476 m long, 2 diameters wide) 2 x 2 x 9e4 bins instead of 4 x 4 x 1.8e5.
SKIN = 0.1     # neighbour skin, in diameters
BIN = 1.0 + SKIN  # bin size, in diameters: the neighbour cutoff (contact distance + skin)

# The thermo output: about ENERGY_LINES rows per run after the first, at least
# THERMO_MIN_STEPS apart, each with the elastic energy of every contact: an equal-style sum
# LAMMPS re-parses at each row (twice: v_total holds it too), ~25 000 instructions per
# contact and parse (measured: 1.7 million a row for the paper chains' 33 contacts and wall,
# as many as ~80 of their steps), left out past ELASTIC_MAX_CONTACTS. The progress bar
# follows a file with the step, about PROGRESS_LINES lines per run (one short formula each).
ENERGY_LINES = 10
PROGRESS_LINES = 100
THERMO_MIN_STEPS = 100
ELASTIC_TERMS_PER_VARIABLE = 200  # terms of the sum per variable (short formulas)
ELASTIC_MAX_CONTACTS = 1000
# LAMMPS' own extras beside the integration (templates/chain.lmp.j2): the wall force's running
# maximum, the thermo's energy rows through the run, the progress file. A run has them all; a
# timing run may leave some out (benchmarks/scale.py measures what they cost), and without
# "wall_max" it cannot be parsed into a Trajectory.
EXTRAS = ("wall_max", "energy", "progress")


def _law(model: ChainModel, body: int) -> tuple:
    """What fixes a body's contacts in LAMMPS: its role, material and radius."""
    return ("striker" if body == 0 else "bead", model.material[body], float(model.radius[body]))


def contact_moduli(model: ChainModel) -> list[tuple[float, float]]:
    """(E with nu = 0 (Pa), R* LAMMPS takes from the radii (m)) of every contact, such that
    LAMMPS' 4/3 (E/2) sqrt(R*) is the model's k."""
    r = model.radius
    out = []
    for c, k in enumerate(model.contact_stiffness):
        r_lammps = hertz.reduced_radius(r[c], r[c + 1])
        out.append((float(hertz.modulus_for(k, r_lammps)), r_lammps))
    return out


def atom_types(model: ChainModel, per_contact: list[tuple[float, float]] | None = None
               ) -> tuple[list[int], list[tuple], dict[tuple[int, int], float]]:
    """(type of each body, law of each type, modulus of each type pair that touches).

    Bodies are typed top to bottom by their law (``_law``). Body b joins the first type of
    its law whose pair with body b-1's type is free or already has contact b-1's modulus;
    if none, its law gets a new type. Each contact's type pair then has its own modulus:
    only contact b-1 registers the pair (type[b-1], type[b]), and later contacts are checked
    against it when they are typed. Types are numbered from 1, in order of first use."""
    moduli = [m for m, _ in (per_contact or contact_moduli(model))]
    types, laws, pairs = [], [], {}
    for b in range(model.n_bodies):
        law = _law(model, b)
        chosen = None
        for t, other in enumerate(laws, start=1):
            if other != law:
                continue
            if b == 0 or pairs.get(_pair(types[-1], t), moduli[b - 1]) == moduli[b - 1]:
                chosen = t
                break
        if chosen is None:
            laws.append(law)
            chosen = len(laws)
        if b > 0:
            pairs[_pair(types[-1], chosen)] = moduli[b - 1]
        types.append(chosen)
    return types, laws, pairs


def _pair(i: int, j: int) -> tuple[int, int]:
    return (i, j) if i <= j else (j, i)


def _type_label(law: tuple, copy: int) -> str:
    """'striker (al2o3)', 'steel316 beads', 'steel316 beads #2' (a type split off its law)."""
    role, material, _ = law
    name = f"striker ({material})" if role == "striker" else f"{material} beads"
    return name + (f" #{copy}" if copy > 1 else "")


def _effect_context(effect) -> dict:
    """What an effect's block (templates/effects/) needs: its fields and its LAMMPS context."""
    return {"template": effect.template, **effect.__dict__, **effect.lammps_context(atom_id)}


def _types_context(model: ChainModel):
    """The types (id, label, radius, bodies) and the touching type pairs (i, j, modulus, stiffness,
    reduced_radius, contacts, label) of the model."""
    per_contact = contact_moduli(model)
    body_type, laws, pair_modulus = atom_types(model, per_contact)
    seen: dict[tuple, int] = {}
    types = []
    for t, law in enumerate(laws, start=1):
        seen[law] = seen.get(law, 0) + 1
        types.append({"id": t, "label": _type_label(law, seen[law]), "radius": law[2],
                      "bodies": body_type.count(t)})
    damping = model.damping
    pairs = []
    for (i, j), modulus in sorted(pair_modulus.items()):
        contacts = [c for c in range(model.n_bodies - 1)
                    if _pair(body_type[c], body_type[c + 1]) == (i, j)]
        c = contacts[0]  # the law fixes R*_LAMMPS, hence k, for every contact of the pair
        # and eta sqrt(R*/R*_LAMMPS), hence gamma / m*, whatever the atoms' masses
        damp = 0.0 if damping is None else damping.lammps_damping(
            damping.contact[c], hertz.reduced_mass(model.mass[c], model.mass[c + 1]),
            per_contact[c][1])
        pairs.append({"i": i, "j": j, "modulus": modulus, "damp": damp,
                      "reduced_radius": per_contact[c][1],
                      "stiffness": float(model.contact_stiffness[c]), "contacts": len(contacts),
                      "label": f"{types[i - 1]['label']} - {types[j - 1]['label']}"})
    return body_type, types, pairs


def _damping_context(model: ChainModel) -> dict | None:
    """The law, eta (1/(m s)) and the wall's LAMMPS damping coefficient of damped contacts
    (None for elastic ones): LAMMPS' wall/gran takes the bead's mass as m* and its radius
    as R*, as the model does."""
    damping = model.damping
    if damping is None:
        return None
    wall = model.wall
    wall_damp = 0.0 if wall is None else damping.lammps_damping(
        damping.wall, model.mass[wall.body], model.radius[wall.body])
    return {"law": damping.law, "coefficient": damping.coefficient, "wall": wall_damp}


def _hertz_energy(stiffness: float, overlap: str) -> str:
    """LAMMPS formula of a zero-tension Hertz contact's elastic energy 2/5 k max(d, 0)^(5/2),
    with max(d, 0) written as (|d| + d)/2 (exact; LAMMPS' formulas have no max of two
    numbers) and the constant 2/5 k / 2^(5/2) folded."""
    return f"{templating.full(0.4 * stiffness * 2.0 ** -2.5)}*(abs({overlap})+({overlap}))^2.5"


def _every(steps: int, lines: int) -> int:
    """Steps between output lines: about lines lines after the first, at least
    THERMO_MIN_STEPS apart (or at the last step of a shorter run)."""
    return max(steps // lines, min(THERMO_MIN_STEPS, steps), 1)


def thermo_context(model: ChainModel, lines: int = ENERGY_LINES,
                   progress_lines: int = PROGRESS_LINES) -> dict:
    """The thermo output's formulas: every (steps, for about lines rows), the kinetic energy,
    the elastic energy of the contacts and the wall (pair granular reports none: a sum over
    the contacts, in chunks of ELASTIC_TERMS_PER_VARIABLE terms, or [] past
    ELASTIC_MAX_CONTACTS), the potential of the body forces (their fixes' scalars, less their
    value at the initial positions, so it starts at 0 like the signals' energy_potential_J) and
    the total; progress_every, the steps between progress lines (0 for progress_lines=0: none)."""
    r, z = model.radius, model.position
    terms = []
    if model.n_bodies - 1 <= ELASTIC_MAX_CONTACTS:
        full = templating.full
        terms = [_hertz_energy(k, f"{full(r[c] + r[c + 1])}-z[{atom_id(c)}]+z[{atom_id(c + 1)}]")
                 for c, k in enumerate(model.contact_stiffness)]
        if model.wall is not None:
            body = model.wall.body
            terms.append(_hertz_energy(model.wall.stiffness, f"{full(r[body])}-z[{atom_id(body)}]"))
    chunks = [" + ".join(terms[i:i + ELASTIC_TERMS_PER_VARIABLE])
              for i in range(0, len(terms), ELASTIC_TERMS_PER_VARIABLE)]
    body_force = model.body_force()
    fixes = [e.lammps_context(atom_id)["fix"] for e in model.effects if e.kind == "body_force"]
    # the fixes' scalars at the initial positions: -(f . z0) summed
    offset = 0.0 if body_force is None else float(-(body_force * z).sum())
    potential = "+".join(f"f_{f}" for f in fixes) + f"-({templating.full(offset)})" if fixes else "0.0"
    elastic = "+".join(f"v_elastic_{i}" for i in range(1, len(chunks) + 1))
    steps = model.scene.run.steps
    return {"every": _every(steps, lines),
            "progress_every": _every(steps, progress_lines) if progress_lines else 0,
            "elastic_chunks": chunks,
            "elastic": elastic, "potential": potential,
            "total": "c_kinetic+v_potential" + ("+v_elastic" if elastic else ""),
            "contacts": model.n_bodies - 1, "max_contacts": ELASTIC_MAX_CONTACTS}


class Body(NamedTuple):
    """One atom of the data file (templates/chain.data.j2): a tuple, whose fields the template
    reads 3x faster than a dict's keys (0.35 s against 1.0 s for 100 000 atoms)."""

    id: int
    type: int
    diameter: float  # m
    density: float   # kg/m^3, its mass over its sphere's volume
    z: float         # m
    vz: float        # m/s
    label: str


def context(model: ChainModel, dumps: bool = True, syntax: dict | None = None,
            extras=EXTRAS, series: Series | None = None) -> dict:
    """Everything chain.lmp.j2 and chain.data.j2 need, from the model and the syntax of the
    LAMMPS that will run it (installation.syntax: its version-dependent keywords; None: the
    newest, the wheel's). dumps=False leaves the per-atom and per-contact dumps out, extras
    (a subset of EXTRAS) says which of LAMMPS' own extras the input has (for timing LAMMPS
    without them: such runs cannot be parsed into a Trajectory); series makes it a slim run,
    whose dumps hold only those bodies and their contacts."""
    unknown = set(extras) - set(EXTRAS)
    if unknown:
        raise ValueError(f"unknown LAMMPS extras {sorted(unknown)}; known: {EXTRAS}")
    if series is not None and series.n_bodies != model.n_bodies:
        raise EngineError(f"{series} is not of this model's {model.n_bodies} bodies")
    scene = model.scene
    body_type, types, pairs = _types_context(model)
    names = ["striker"] + [f"bead {b}" for b in range(1, model.n_bodies)]
    run = scene.run
    diameter = 2.0 * model.radius
    bodies = [Body(atom_id(i), body_type[i], diameter[i],
                   model.mass[i] / (math.pi * diameter[i] ** 3 / 6.0), model.position[i],
                   model.velocity[i], names[i]) for i in range(model.n_bodies)]
    width = float(diameter.max())
    return {
        "template": "chain.lmp.j2", "scene_name": scene.name, "scene_path": scene.path,
        "lammps": installation.syntax() if syntax is None else syntax,
        "description": " ".join(scene.description.split()) or "(no description)",
        "data_file": paths.LAMMPS_DATA,
        "types": types, "type_pairs": pairs,
        "default_modulus": max(p["modulus"] for p in pairs),
        "skin": SKIN * width, "bin_size": BIN * width,
        "timestep": run.timestep, "steps": run.steps, "dump_every": run.steps_per_output,
        "time_scale": model.shortest_time_scale(),
        "effects": [_effect_context(e) for e in model.effects],
        "damping": _damping_context(model),
        "wall_fix": WALL_FIX if model.wall is not None else "",
        "wall_max_tag": WALL_MAX_TAG,
        # without its energy rows, the thermo prints at the first and the last step only
        "dumps": dumps, "extras": tuple(extras),
        "thermo": thermo_context(model, ENERGY_LINES if "energy" in extras else 1,
                                 PROGRESS_LINES if "progress" in extras else 0),
        "series": None if series is None else {"ids": [atom_id(b) for b in series.bodies]},
        "atoms_dump": paths.ATOMS_DUMP, "contacts_dump": paths.CONTACTS_DUMP,
        "progress_file": paths.LAMMPS_PROGRESS,
        "box": {"xlo": -width, "xhi": width, "ylo": -width, "yhi": width,
                "zlo": min(0.0, model.position.min()) - width,
                "zhi": model.position.max() + 10.0 * width},
        "bodies": bodies,
    }


def render(model: ChainModel, workdir: Path, dumps: bool = True, syntax: dict | None = None,
           extras=EXTRAS, series: Series | None = None) -> Path:
    """Write the input and data files for the model into workdir, in the syntax of the LAMMPS
    that will run them (context; series: a slim run's); return the input's path."""
    workdir = Path(workdir)
    ctx = context(model, dumps, syntax, extras, series)
    write_text(workdir / paths.LAMMPS_DATA, templating.render("chain.data.j2", ctx))
    write_text(workdir / paths.LAMMPS_INPUT, templating.render("chain.lmp.j2", ctx))
    return workdir / paths.LAMMPS_INPUT
