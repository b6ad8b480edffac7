"""What the disagreement studies share: their configuration, the claims' scenes and how a
study varies them, the reference runs, reading numbers off a sweep, and the style of their
sentences, tables and figures.

Runs are the reference engine's (it agrees with LAMMPS to round-off on these scenes: the
report's cross-code section) at each scene's own timestep, refused beyond the accurate range
of analysis.model.limits at the run's striker and added force, and checked by
analysis.measure.health. A striker energy is scaled through its speed (energy ~ speed^2).
"""

import math
from dataclasses import replace

import numpy as np
from matplotlib.ticker import FuncFormatter, LogLocator, MaxNLocator, NullFormatter

from analysis import paths
from analysis.engines import reference
from analysis.errors import InputError
from analysis.measure import health, observables
from analysis.measure.runs import Run
from analysis.model import chain, limits
from analysis.paper import claims
from analysis.plots.style import save
from analysis.setup import scenes
from analysis.setup.scenes import Scene, Section
from analysis.setup.schema import load_validated

CLAIMS = {c.key: c for c in claims.CLAIMS}
SCHEMA = "disagreements.schema.json"
# The alternating chain against the double container under each striker: the claims whose
# scenes are (the alternating chain, the double container) with that striker. Here, not in
# the alternating study: load_config checks its readings against these scenes.
LOADINGS = {"shock": "alternating_worse", "solitary": "alternating_no_reflections"}


def claims_named(*keys: str) -> tuple[claims.Claim, ...]:
    """The claims of the claims table with these keys, in this order."""
    return tuple(CLAIMS[k] for k in keys)


def holds(verdict: str) -> bool:
    """Whether a claim's verdict (analysis.paper.claims) says the model agrees."""
    return verdict.startswith("agrees")


# ---- configuration ------------------------------------------------------------------------

def load_scene(name: str, scenes_dir=paths.SCENES) -> Scene:
    return scenes.load(paths.scene_file(name, scenes_dir))


def reading_chain(reading: dict, scene: Scene, where: str = "") -> tuple[Section, ...]:
    """A reading's chain (its segments from the top down; ``alternate``: beads of the two
    materials in turn, the first on top), a material's beads as in scene, neighbouring runs
    of one material joined into one section."""
    like = {s.material.name: s for s in scene.chain}
    beads: list[Section] = []
    for j, segment in enumerate(reading["chain"]):
        names = [segment["material"]] if "material" in segment else segment["alternate"]
        for name in names:
            if name not in like:
                raise InputError(paths.DISAGREEMENTS_STUDY, f"{where}.chain[{j}]",
                                 f"{scene.name} has no {name} beads to take the mass from",
                                 f"use one of {', '.join(like)}")
        beads += [like[names[i % len(names)]] for i in range(segment["count"])]
    joined: list[Section] = []
    for bead in beads:
        if joined and joined[-1].material == bead.material:
            joined[-1] = replace(joined[-1], count=joined[-1].count + 1)
        else:
            joined.append(replace(bead, count=1))
    return tuple(joined)


def load_config(path=paths.DISAGREEMENTS_STUDY, scenes_dir=paths.SCENES) -> dict:
    """The studies' configuration, validated against its closed schema, then checked for what
    a schema cannot: every sweep's ends in order, each reading's materials and length against
    the claim's alternating scene, the sensor pairs inside the steel section."""
    config = load_validated(path, SCHEMA)
    for study, spec in config.items():
        for sweep, ends in spec.items():
            if isinstance(ends, dict) and "smallest" in ends and ends["smallest"] > ends["largest"]:
                raise InputError(path, f"{study}.{sweep}", f"smallest {ends['smallest']:g} is "
                                 f"above largest {ends['largest']:g}",
                                 "give the sweep's ends in order")
    _check_readings(config["alternating"], path, scenes_dir)
    _check_sensor_pairs(config["steel_speed"], path, scenes_dir)
    return config


def _check_readings(alternating: dict, path, scenes_dir) -> None:
    """Refuse a reading of the alternating chain with a material its scenes lack, or with fewer
    beads than their sensors and bottom_beads need."""
    for key in LOADINGS.values():
        scene = load_scene(CLAIMS[key].scenes[0], scenes_dir)
        need = max(max(scene.sensors.values()), alternating["bottom_beads"])
        for i, reading in enumerate(alternating["readings"]):
            where = f"alternating.readings[{i}]"
            count = sum(s.count for s in reading_chain(reading, scene, where))
            if count < need:
                raise InputError(path, f"{where}.chain", f"{count} beads, fewer than the "
                                 f"{need} that {scene.name}'s sensors and bottom_beads need",
                                 f"give the reading at least {need} beads")


def _check_sensor_pairs(steel_speed: dict, path, scenes_dir) -> None:
    """Refuse a sensor pair that is not two beads in order in the steel scene's top section."""
    steel = load_scene(CLAIMS["steel_speed"].scenes[0], scenes_dir)
    top = steel.chain[0].count
    for i, (first, last) in enumerate(steel_speed["sensor_pairs"]):
        if not first < last <= top:
            raise InputError(path, f"steel_speed.sensor_pairs[{i}]", f"[{first}, {last}] is "
                             f"not two beads in order in {steel.name}'s top section (beads "
                             f"1-{top})", f"give first < last <= {top}")


# ---- sweeps and the scenes they vary ------------------------------------------------------

def log_spaced(spec: dict, keep: float = 1.0) -> list[float]:
    """spec's count values log-spaced from smallest to largest, and keep (the scene's own)."""
    values = np.geomspace(spec["smallest"], spec["largest"], spec["count"])
    return sorted({*(float(v) for v in values), float(keep)})


def evenly_spaced(spec: dict, keep: float) -> list[float]:
    """spec's count values evenly spaced from smallest to largest, and keep (the scene's own)."""
    values = np.linspace(spec["smallest"], spec["largest"], spec["count"])
    return sorted({*(float(v) for v in values), float(keep)})


def striker_speed_factors(spec: dict) -> list[float]:
    """The realisations' factors on the striker's speed: 1 + u, u uniform in [-spread, spread],
    drawn with the seed."""
    rng = np.random.default_rng(spec["seed"])
    spread = spec["striker_speed_spread"]
    return [float(1.0 + u) for u in rng.uniform(-spread, spread, spec["count"])]


def energy_scaled(scene: Scene, factor: float) -> Scene:
    """The scene with its striker's energy times factor (its speed times sqrt(factor))."""
    return scenes.with_striker_speed_scaled(scene, math.sqrt(factor))


def with_added_force(scene: Scene, force: float) -> Scene:
    """The scene with its added force (on the same beads) set to force (N)."""
    return replace(scene, added_force=replace(scene.added_force, force=force))


# ---- runs ---------------------------------------------------------------------------------

def simulate(scene: Scene) -> Run:
    """The reference run of a scene, refused (InputError) at a timestep beyond the accurate
    range of analysis.model.limits for it, and checked by analysis.measure.health."""
    model = chain.build(scene)
    limit = limits.accurate_timestep(model)
    if scene.run.timestep > limit:
        raise InputError(paths.DISAGREEMENTS_STUDY, scene.name, f"its timestep "
                         f"{scene.run.timestep:g} s is beyond the accurate range ({limit:.3g} s) "
                         "at the study's strongest striker or added force",
                         "narrow the sweep")
    traj = reference.simulate(model)
    table = observables.signals(model, traj)
    health.check(model, traj, energies=table)
    return Run(model, traj, table)


# ---- reading a sweep ----------------------------------------------------------------------

def interpolated(xs, ys, target: float) -> float | None:
    """The x at which y first reaches target, linearly interpolated in log x against log y
    between the two sweep points around it (xs increasing, ys positive); None if the sweep
    does not reach it."""
    lx, ly, lt = np.log(xs), np.log(ys), math.log(target)
    for i in range(len(xs) - 1):
        if (ly[i] - lt) * (ly[i + 1] - lt) <= 0 and ly[i] != ly[i + 1]:
            return float(np.exp(lx[i] + (lt - ly[i]) / (ly[i + 1] - ly[i]) * (lx[i + 1] - lx[i])))
    return None


def weak_from(xs, changes, level: float) -> float | None:
    """The x from which |change| stays below level to the end of the sweep (xs increasing):
    interpolated in log x between the last point at or above level and the next; xs[0] if no
    point is at or above it; None if the last point is."""
    above = [i for i, c in enumerate(changes) if abs(c) >= level]
    if not above:
        return float(xs[0])
    i = above[-1]
    if i == len(xs) - 1:
        return None
    a, b = abs(changes[i]), abs(changes[i + 1])
    lx0, lx1 = math.log(xs[i]), math.log(xs[i + 1])
    return float(math.exp(lx0 + (a - level) / (a - b) * (lx1 - lx0)))


# ---- words --------------------------------------------------------------------------------

def spans(values: list[float], chosen: list[bool], unit: str) -> str:
    """The runs of consecutive chosen values as text ("0.25 N", "3-5 N", joined by "and")."""
    runs, current = [], []
    for value, pick in zip(values, chosen, strict=True):
        if pick:
            current.append(value)
        elif current:
            runs.append(current)
            current = []
    if current:
        runs.append(current)
    words = [f"{r[0]:g} {unit}" if len(r) == 1 else f"{r[0]:g}-{r[-1]:g} {unit}" for r in runs]
    return " and ".join(words) if words else "none"


# ---- figures (in the style of analysis.paper.figures) -------------------------------------

PAPER = {"color": "C3", "lw": 0.9, "ls": ":"}   # the paper's value


def finish(fig, title: str, base, rect=None) -> list:
    """Title the figure (top left), lay it out (inside rect, if given) and write it as
    base.png and base.pdf; the paths written."""
    fig.suptitle(title, x=0.01, ha="left", fontsize="large")
    fig.tight_layout(rect=rect)
    return save(fig, base)


def plain_log(ax, which: str = "both") -> None:
    """Log axes labelled 1, 2, 5, 10, 20, ... (no powers of ten, no crowded minor labels)."""
    for axis in ([ax.xaxis, ax.yaxis] if which == "both" else [getattr(ax, f"{which}axis")]):
        axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
        axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        axis.set_minor_formatter(NullFormatter())


def count_ticks(axis) -> None:
    """Integer ticks on an axis of counts."""
    axis.set_major_locator(MaxNLocator(integer=True))
