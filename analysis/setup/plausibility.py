"""Unit slips: numbers the scene schema accepts that are implausible in the scene's units (m,
kg, s, m/s), each named with the slip that most likely made it (grams written as kilograms,
millimetres as metres...). ``refuse`` raises InputError where running is pointless (scenes.load
calls it); ``warnings`` gives one line each for what can still make sense to run (the run's
summary carries them, analysis.runner.warnings_of); ``mass_slips`` and ``with_plausible_masses``
let the timestep guard tell masses that are off from a timestep that is too long. The scene
given is a scenes.Scene (not imported: scenes imports this module).

Refused or warned, and why:
- a bead diameter outside DIAMETER_RANGE: refused (a unit slip, or beads the model does not
  describe: below it adhesion, which the model leaves out, dominates);
- a striker faster than MAX_SPEED: refused (the first contact alone is far past Hertz's
  small-strain range: the run would say nothing about the beads);
- a bead's mass over its volume more than DENSITY_FACTOR from its material's density: a warning
  (hollow beads and deliberate mass contrasts are meant: inputs/scenes/hard/mass_ratio_1000.yaml
  has 0.45 mg steel beads), refused only when denser than any solid (DENSEST_SOLID);
- a striker mass outside STRIKER_RANGE: a warning (the rod's size is not in the scene, so a
  mass outside the range may be meant: a hammer, a disc);
- a drop height over MAX_DROP_HEIGHT: a warning (a tall drop can be meant).
"""

import math
from dataclasses import dataclass, replace

from analysis.errors import InputError

# Beads from 0.1 mm to 0.1 m: a range of 1000, so a factor-1000 slip of any bead inside it (mm
# written as m: 4.76 for 4.76e-3; or mm converted to m twice) lands outside it. Below 0.1 mm
# adhesion, which the model leaves out, outweighs a steel bead's weight hundreds of times
# (JKR pull-off 3/2 pi w R* with w ~ 0.1 J/m^2, surfaces in air: 1e-5 N against 4e-8 N).
DIAMETER_RANGE = (1e-4, 0.1)  # m
# 180x the paper's 0.28 m/s and 5x the fastest hard case (hard/steel_chain_10ms.yaml, 10 m/s):
# at 50 m/s the striker's first contact alone overlaps 3.8 % of a steel bead's radius and 15 %
# of a PTFE bead's (hertz.peak_overlap), 2-8x the end of Hertz's small-strain range
# (limits.HERTZ_OVERLAP_LIMIT), so the run says nothing about the beads. A speed in mm/s or a
# drop height of over 127 m gets there.
MAX_SPEED = 50.0  # m/s
# The paper's beads are within 1 % of their material's density (0.45 g of steel: 7969 kg/m^3,
# 0.123 g of PTFE: 2178) and the beads' diameter tolerance moves a mass by under 2 %
# (inputs/studies/ensembles.yaml); a unit slip moves it 1000x. 2x is far from both.
DENSITY_FACTOR = 2.0
# Osmium, the densest solid (22.59 g/cm^3, CRC Handbook of Chemistry and Physics): a bead
# denser than it is a bead of no material, so the run is refused (a lighter one may be hollow).
DENSEST_SOLID = 22_590.0  # kg/m^3
# A bead mass that fits another of the scene's materials this closely (rounded to two digits
# and within its tolerance, as the paper's are to 1 %) names that material as the slip.
OTHER_MATERIAL_FIT = 0.1
# The striker is a rod whose length and width the scene does not give, so its density cannot
# be checked. Its mass is compared with a plausible range instead, in spheres of its material
# with the bead's diameter (so that the range follows the bead size): the paper's rods are 2.1
# (0.47 g) and 280 (63 g) of them. 0.1 is a disc of the bead's width a fifteenth of it thick;
# 1000 is a rod three beads wide and 74 long, a hammer more than a striker. The light rod's
# mass in grams written as kg (2090) or converted twice (0.0021) lands outside by 2x or more.
STRIKER_RANGE = (0.1, 1000.0)
# The paper drops its rods from 4 mm; a drop height in mm written as m is over 1 m for any drop
# of 1 mm or more (the paper's 3.99 gives 8.8 m/s, under MAX_SPEED: this is what names it).
MAX_DROP_HEIGHT = 1.0  # m

# (factor, slip): a value this many times the plausible one was most likely written so
MASS_SLIPS = ((1e3, "a mass in g written as kg"), (1e6, "a mass in mg written as kg"),
              (1e-3, "a mass converted from g to kg twice"))
LENGTH_SLIPS = ((1e3, "a length in mm written as m"), (1e2, "a length in cm written as m"),
                (1e-3, "a length converted from mm to m twice"))
SPEED_SLIPS = ((1e3, "a speed in mm/s written as m/s"), (1e2, "a speed in cm/s written as m/s"))


@dataclass(frozen=True)
class Slip:
    key: str      # the scene's key, e.g. chain[0].mass
    problem: str  # the value and what is implausible about it
    likely: str   # the slip that most likely made it
    fix: str
    pointless: bool = False  # refused (True) or warned about

    def __str__(self) -> str:
        return f"{self.key}: {self.problem}: {self.likely}; fix: {self.fix}"


def _likely(value: float, slips, plausible) -> str:
    """The first slip whose correction (value / factor) is plausible, with the two numbers."""
    for factor, slip in slips:
        if plausible(value / factor):
            return f"likely {slip} ({value:g} for {value / factor:g})"
    return "likely a number in another unit"


def _bead_volume(scene) -> float:
    return math.pi * scene.bead_diameter**3 / 6.0


def _fits(density: float, expected: float) -> bool:
    """Whether a bead's density is within DENSITY_FACTOR of its material's."""
    return 1.0 / DENSITY_FACTOR <= density / expected <= DENSITY_FACTOR


def _diameter(scene) -> Slip | None:
    low, high = DIAMETER_RANGE
    d = scene.bead_diameter
    if low <= d <= high:
        return None
    return Slip("bead_diameter", f"{d:g} m is outside {low:g} to {high:g} m (the beads of a "
                "granular chain)", _likely(d, LENGTH_SLIPS, lambda x: low <= x <= high),
                "give the diameter in m (the paper's beads: 0.00476)", pointless=True)


def _speed(scene) -> Slip | None:
    striker = scene.striker
    v = striker.velocity
    if v <= MAX_SPEED:
        return None
    where = f"is over {MAX_SPEED:g} m/s, far past Hertz's elastic small-strain range"
    if striker.drop_height is None:
        return Slip("striker.velocity", f"{v:g} m/s {where}",
                    _likely(v, SPEED_SLIPS, lambda x: x <= MAX_SPEED),
                    "give the speed in m/s (the paper's: 0.28)", pointless=True)
    h = striker.drop_height  # the speed goes as sqrt(h)
    return Slip("striker.drop_height", f"{h:g} m gives an impact at {v:.3g} m/s, which {where}",
                _likely(h, LENGTH_SLIPS, lambda x: v * math.sqrt(x / h) <= MAX_SPEED),
                "give the height in m (the paper's: 0.00399)", pointless=True)


def _beads(scene) -> list[Slip]:
    """One slip per distinct (material, mass) of the chain off its material's density."""
    volume, found, seen = _bead_volume(scene), [], {}
    for i, section in enumerate(scene.chain):
        seen.setdefault((section.material.name, section.mass), []).append(i)
    others = {s.material.name: s.material for s in scene.chain}
    for material in (scene.striker.material, scene.wall):
        if material is not None:
            others[material.name] = material
    for (name, mass), sections in seen.items():
        material = others[name]
        density, expected = mass / volume, material.density
        if _fits(density, expected):
            continue
        ratio = density / expected
        others_like = len(sections) - 1
        more = (f" (and {others_like} more section{'s' if others_like > 1 else ''} like it)"
                if others_like else "")
        times = f"{ratio:.3g}x" if ratio > 1.0 else f"1/{1.0 / ratio:.4g} of"
        problem = (f"{mass:g} kg per bead{more} makes {scene.bead_diameter * 1e3:.3g} mm "
                   f"{name} beads of {density:.3g} kg/m^3, {times} {name}'s {expected:g} kg/m^3")
        pointless = density > DENSEST_SOLID
        if pointless:
            problem += f", denser than any solid (osmium: {DENSEST_SOLID:g} kg/m^3)"
        fits = [o for o in others.values() if o.name != name
                and abs(density / o.density - 1.0) <= OTHER_MATERIAL_FIT]
        likely = (f"likely the material: it fits {fits[0].name} ({fits[0].density:g} kg/m^3)"
                  if fits else _likely(mass, MASS_SLIPS,
                                       lambda m, e=expected: _fits(m / volume, e)))
        found.append(Slip(f"chain[{sections[0]}].mass", problem, likely,
                          f"give the mass in kg ({name} beads of this diameter weigh "
                          f"{expected * volume:.3g} kg), or leave it out for density x volume",
                          pointless))
    return found


def _striker_sphere(scene) -> float:
    """The mass (kg) of a sphere of the striker's material with the bead's diameter."""
    return scene.striker.material.density * _bead_volume(scene)


def _striker(scene) -> Slip | None:
    low, high = STRIKER_RANGE
    mass, sphere = scene.striker.mass, _striker_sphere(scene)
    if low <= mass / sphere <= high:
        return None
    name = scene.striker.material.name
    return Slip("striker.mass", f"{mass:g} kg is {mass / sphere:.3g} {name} spheres of the "
                f"bead's diameter ({sphere:.3g} kg each), outside a striker rod's plausible "
                f"{low:g} to {high:g} (the paper's 0.47 g and 63 g rods: 2.1 and 280)",
                _likely(mass, MASS_SLIPS, lambda m: low <= m / sphere <= high),
                "give the mass in kg (the paper's rods: 0.00047 and 0.063)")


def _drop_height(scene) -> Slip | None:
    h = scene.striker.drop_height
    if h is None or h <= MAX_DROP_HEIGHT:
        return None
    return Slip("striker.drop_height", f"{h:g} m (an impact at {scene.striker.velocity:.3g} "
                f"m/s) is over {MAX_DROP_HEIGHT:g} m",
                _likely(h, LENGTH_SLIPS, lambda x: x <= MAX_DROP_HEIGHT),
                "give the height in m (the paper's: 0.00399)")


def _all(scene) -> list[Slip]:
    """Every slip of the scene, the diameter's first (it makes every density wrong)."""
    found = [_diameter(scene), *_beads(scene), _speed(scene), _striker(scene),
             _drop_height(scene)]
    return [slip for slip in found if slip is not None]


def refuse(scene) -> None:
    """Raise InputError at the scene's first slip that makes running pointless."""
    for slip in _all(scene):
        if slip.pointless:
            raise InputError(scene.path, slip.key, f"{slip.problem}: {slip.likely}", slip.fix)


def warnings(scene) -> list[str]:
    """One line per slip that can still make sense to run: key, value, likely slip, fix."""
    return [str(slip) for slip in _all(scene) if not slip.pointless]


def mass_slips(scene) -> list[Slip]:
    """The beads' and the striker's masses that are off (warned about: the refused ones never
    get past scenes.load)."""
    return [s for s in [*_beads(scene), _striker(scene)] if s is not None and not s.pointless]


def with_plausible_masses(scene):
    """The scene with each bead off its material's density given density x volume, and a
    striker outside STRIKER_RANGE moved to the range's nearer end."""
    volume = _bead_volume(scene)
    chain = tuple(s if _fits(s.mass / volume, s.material.density)
                  else replace(s, mass=s.material.density * volume) for s in scene.chain)
    sphere, (low, high) = _striker_sphere(scene), STRIKER_RANGE
    mass = min(max(scene.striker.mass, low * sphere), high * sphere)
    return replace(scene, chain=chain, striker=replace(scene.striker, mass=mass))
