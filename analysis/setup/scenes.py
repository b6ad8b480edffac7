"""Scenes: one vertical chain struck from above, read from inputs/scenes/<name>.yaml.

``load`` validates the file against the closed schema inputs/schemas/scene.schema.json,
then checks what a schema cannot (materials exist, bead numbers are in the chain, the
output interval is a whole number of timesteps, no unit slip that makes running pointless:
analysis.setup.plausibility), and returns a frozen ``Scene``.
``figure_scenes`` reads which scenes each figure across scenes shows (their ``figures`` key);
``dump`` writes a Scene back as a file that loads to the same scene.
Lengths in m, masses in kg, forces in N, times in s; bead 1 is the top bead.
"""

import math
from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path

import yaml

from analysis.errors import InputError
from analysis.paths import MATERIALS
from analysis.setup import plausibility
from analysis.setup.materials import Material, load_materials
from analysis.setup.schema import load_validated

# Used to turn a drop height into an impact speed when the scene itself has no gravity:
# the experiment's striker fell on Earth even if a scene switches gravity off in the chain.
EARTH_GRAVITY = 9.81  # m/s^2


@dataclass(frozen=True)
class Section:
    material: Material
    count: int
    mass: float  # kg per bead


@dataclass(frozen=True)
class Striker:
    material: Material
    mass: float               # kg
    velocity: float           # m/s, downward, at first contact
    tip_radius: float | None  # m; None for a flat-ended rod
    drop_height: float | None  # m, as given (None when the velocity was given)


@dataclass(frozen=True)
class AddedForceSpec:
    """The scene's added_force key; the model turns it into the AddedForce effect."""

    beads: tuple[int, ...]  # bead numbers, 1 = top
    force: float            # N, downward, on each listed bead


@dataclass(frozen=True)
class DissipationSpec:
    """The scene's dissipation key; the model turns it into the ContactDamping effect."""

    law: str            # "viscoelastic" (LAMMPS pair granular's damping viscoelastic)
    coefficient: float  # 1/(m s), eta of F_damp = eta m* sqrt(R* delta) d(delta)/dt
    # eta of particular material pairs, keyed by pair_key ("wall" for the wall); the rest: coefficient
    pairs: dict[frozenset, float] = field(default_factory=dict)

    def eta(self, first: str, second: str) -> float:
        """eta (1/(m s)) of the contact of materials first and second ("wall": the wall)."""
        return self.pairs.get(pair_key(first, second), self.coefficient)


WALL = "wall"  # the wall's name in dissipation.pairs
DAMPED = "_damped"  # a damped variant's file stem: its elastic scene's, with this suffix


def pair_key(first: str, second: str) -> frozenset:
    """A material pair, either order."""
    return frozenset((first, second))


@dataclass(frozen=True)
class Run:
    duration: float         # s
    timestep: float         # s
    output_interval: float  # s

    @property
    def steps(self) -> int:
        return round(self.duration / self.timestep)

    @property
    def steps_per_output(self) -> int:
        return round(self.output_interval / self.timestep)


@dataclass(frozen=True)
class Scene:
    name: str
    description: str
    path: str
    bead_diameter: float
    chain: tuple[Section, ...]
    striker: Striker
    wall: Material | None
    gravity: float | None
    added_force: AddedForceSpec | None
    sensors: dict[str, int]
    run: Run
    figures: tuple[str, ...] = ()  # the figures across scenes it appears in (its figures key)
    dissipation: DissipationSpec | None = None  # None: elastic contacts

    @property
    def bead_count(self) -> int:
        return sum(section.count for section in self.chain)

    def with_run(self, timestep: float | None = None, duration: float | None = None,
                 output_interval: float | None = None) -> "Scene":
        """The same scene with another timestep, duration or output interval."""
        run = Run(duration=self.run.duration if duration is None else duration,
                  timestep=self.run.timestep if timestep is None else timestep,
                  output_interval=(self.run.output_interval if output_interval is None
                                   else output_interval))
        _check_run(run, self.path, "--timestep" if output_interval is None else
                   "--output-interval", "--duration", "--timestep")
        return replace(self, run=run)


def impact_speed(drop_height: float, gravity: float | None) -> float:
    """sqrt(2 g h) (m/s); Earth's gravity when the scene has none (see EARTH_GRAVITY)."""
    return math.sqrt(2.0 * (gravity or EARTH_GRAVITY) * drop_height)


def with_striker_speed_scaled(scene: Scene, factor: float) -> Scene:
    """The same scene with the striker's impact speed multiplied by factor (a perturbation)."""
    return replace(scene, striker=replace(scene.striker, velocity=scene.striker.velocity * factor))


def is_whole(ratio: float) -> bool:
    """Whether a ratio of two times is a whole number of at least 1 (to 1e-9 relative)."""
    return abs(ratio - round(ratio)) <= 1e-9 * max(1.0, abs(ratio)) and round(ratio) >= 1


def short_timestep(interval: float, largest: float) -> float:
    """The largest timestep within largest (s) that divides interval into 2^a 5^b steps: it has
    as few digits as the interval (5e-07 / 20 = 2.5e-08), so it can be typed as printed and
    the output interval accepts it (is_whole), unlike a rounded limit (3.8e-08)."""
    ratio = interval / largest * (1.0 + 1e-9)  # the 12 digits kept below stay within largest
    steps = min(2**a * 5**b for a in range(64) for b in range(28) if 2**a * 5**b >= ratio)
    return float(f"{interval / steps:.12g}")


def _check_run(run: Run, path, interval_key: str, duration_key: str,
               timestep_key: str = "run.timestep") -> None:
    for key, value in ((timestep_key, run.timestep), (duration_key, run.duration)):
        if not (math.isfinite(value) and value > 0.0):
            raise InputError(path, key, f"{value!r} is not a positive finite time",
                             "give a time in s greater than 0")
    if not is_whole(run.output_interval / run.timestep):
        raise InputError(path, interval_key,
                         f"output interval {run.output_interval:g} s is not a whole number of "
                         f"timesteps of {run.timestep:g} s",
                         "choose a timestep that divides the output interval")
    if not is_whole(run.duration / run.output_interval):
        raise InputError(path, duration_key,
                         f"duration {run.duration:g} s is not a whole number of output "
                         f"intervals of {run.output_interval:g} s",
                         "make the duration a multiple of the output interval")


def _material(materials: dict[str, Material], name: str, path, key: str) -> Material:
    try:
        return materials[name]
    except KeyError:
        raise InputError(path, key, f"unknown material '{name}'",
                         f"use one of {', '.join(sorted(materials))} or add it to "
                         "inputs/materials.yaml") from None


def load(path, materials_path=MATERIALS) -> Scene:
    """Read, validate and freeze a scene file. An unchanged file (and materials file) is read
    once per process: a Scene is frozen, and the Snakefile asks for each scene several times."""
    try:
        stamps = tuple((str(p), Path(p).stat().st_mtime_ns, Path(p).stat().st_size)
                       for p in (path, materials_path))
    except OSError:  # a missing file: read it, for the one-line error
        return _read(Path(path), materials_path)
    return _read_once(stamps)


@lru_cache(maxsize=256)
def _read_once(stamps: tuple) -> Scene:
    (path, _, _), (materials_path, _, _) = stamps
    return _read(Path(path), materials_path)


def _read(path: Path, materials_path) -> Scene:
    data = load_validated(path, "scene.schema.json")
    if data["name"] != path.stem:
        raise InputError(path, "name", f"'{data['name']}' differs from the file name '{path.stem}'",
                         "name the file <name>.yaml (the pipeline knows scenes by file name)")
    materials = load_materials(materials_path)
    diameter = data["bead_diameter"]
    volume = math.pi * diameter**3 / 6.0

    chain = tuple(
        Section(material=(m := _material(materials, s["material"], path, f"chain[{i}].material")),
                count=s["count"], mass=s.get("mass", m.density * volume))
        for i, s in enumerate(data["chain"])
    )
    bead_count = sum(s.count for s in chain)

    striker_data = data["striker"]
    has_height, has_velocity = "drop_height" in striker_data, "velocity" in striker_data
    if has_height == has_velocity:
        raise InputError(path, "striker", "give exactly one of drop_height and velocity",
                         "keep drop_height (m) or velocity (m/s), not both or neither")
    gravity = data.get("gravity")
    if has_height:
        velocity = impact_speed(striker_data["drop_height"], gravity)
    else:
        velocity = striker_data["velocity"]
    striker = Striker(material=_material(materials, striker_data["material"], path,
                                         "striker.material"),
                      mass=striker_data["mass"], velocity=velocity,
                      tip_radius=striker_data.get("tip_radius"),
                      drop_height=striker_data.get("drop_height"))

    wall = None
    if "wall" in data:
        wall = _material(materials, data["wall"]["material"], path, "wall.material")

    added = None
    if "added_force" in data:
        beads = tuple(data["added_force"]["beads"])
        for j, bead in enumerate(beads):
            if bead > bead_count:
                raise InputError(path, f"added_force.beads[{j}]",
                                 f"bead {bead} is not in the chain of {bead_count} beads",
                                 f"use bead numbers 1..{bead_count} (1 = top)")
        added = AddedForceSpec(beads=beads, force=data["added_force"]["force"])

    sensors = dict(data["sensors"])
    for name, bead in sensors.items():
        if bead > bead_count:
            raise InputError(path, f"sensors.{name}",
                             f"bead {bead} is not in the chain of {bead_count} beads",
                             f"use a bead number 1..{bead_count} (1 = top)")

    run = Run(**data["run"])
    _check_run(run, path, "run.output_interval", "run.duration")

    scene = Scene(name=data["name"], description=data.get("description", ""), path=str(path),
                  bead_diameter=diameter, chain=chain, striker=striker, wall=wall,
                  gravity=gravity, added_force=added, sensors=sensors, run=run,
                  figures=tuple(data.get("figures", ())),
                  dissipation=_dissipation(data.get("dissipation"), materials, path))
    plausibility.refuse(scene)  # unit slips that make running pointless (the rest: warnings)
    return scene


def _dissipation(data: dict | None, materials: dict, path) -> DissipationSpec | None:
    """The dissipation key, its pairs checked against the materials (and the wall)."""
    if data is None:
        return None
    pairs = {}
    for key, eta in data.get("pairs", {}).items():
        names = key.split("-")
        unknown = [n for n in names if n not in materials and n != WALL]
        if unknown:
            raise InputError(path, f"dissipation.pairs.{key}", f"unknown material '{unknown[0]}'",
                             f"name two of {', '.join(sorted(materials))} (or {WALL}), as a-b")
        if WALL in names and names.count(WALL) == 2:
            raise InputError(path, f"dissipation.pairs.{key}", "the wall does not touch itself",
                             f"use {WALL}-<bead material>")
        pairs[pair_key(*names)] = eta
    return DissipationSpec(law=data["law"], coefficient=data["coefficient"], pairs=pairs)


def figure_scenes(files) -> dict[str, list[str]]:
    """Each figure across scenes -> the scenes (file stems) of files whose ``figures`` key
    lists it, in the order of files; a figure no file lists is absent. The pipeline's
    summary_figures rule and analysis.paper.figures both take their scenes from here."""
    chosen: dict[str, list[str]] = {}
    for path in files:
        for figure in load(path).figures:
            chosen.setdefault(figure, []).append(Path(path).stem)
    return chosen


def dump(scene: Scene) -> str:
    """A scene's file, in the keys of inputs/schemas/scene.schema.json: ``load`` of it gives
    the same scene, every number to the last bit (floats written by repr)."""
    striker = {"material": scene.striker.material.name, "mass": scene.striker.mass}
    if scene.striker.drop_height is not None:
        striker["drop_height"] = scene.striker.drop_height
    else:
        striker["velocity"] = scene.striker.velocity
    if scene.striker.tip_radius is not None:
        striker["tip_radius"] = scene.striker.tip_radius
    data = {"name": scene.name, "description": scene.description,
            "bead_diameter": scene.bead_diameter,
            "chain": [{"material": s.material.name, "count": s.count, "mass": s.mass}
                      for s in scene.chain],
            "striker": striker}
    if scene.wall is not None:
        data["wall"] = {"material": scene.wall.name}
    if scene.gravity is not None:
        data["gravity"] = scene.gravity
    if scene.added_force is not None:
        data["added_force"] = {"beads": list(scene.added_force.beads),
                               "force": scene.added_force.force}
    if scene.dissipation is not None:
        data["dissipation"] = {"law": scene.dissipation.law,
                               "coefficient": scene.dissipation.coefficient}
        if scene.dissipation.pairs:
            data["dissipation"]["pairs"] = {
                "-".join(sorted(pair, key=lambda n: (n == WALL, n)) * (2 if len(pair) == 1 else 1)): eta
                for pair, eta in scene.dissipation.pairs.items()}
    data["sensors"] = dict(scene.sensors)
    data["run"] = {"duration": scene.run.duration, "timestep": scene.run.timestep,
                   "output_interval": scene.run.output_interval}
    if scene.figures:
        data["figures"] = list(scene.figures)
    return yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)
