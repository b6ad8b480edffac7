"""The design search's space and files (issue 12): the arrangements of a fixed inventory of
beads of two materials, the loadings they are judged under, and the scene files of the best.

An arrangement is the chain's bead order, top to bottom, as a string of material letters
(``"S"`` for the inventory's stiffer material, ``"P"`` for the other), or equivalently its
blocks, the runs of one material (``S8-P5-S6-P5-S8`` is the paper's double container). Every
candidate is judged as the scene file of that arrangement would be: a loading's base scene
(inputs/studies/design.yaml: striker, drop height, gravity, added force, wall, timestep) with
a new ``chain`` of analysis.setup.scenes.Section and the run's duration set to the judging
window, built by analysis.model.chain.build. A loading with an ``ensemble`` (the shock: its
wall peak is chaotic) judges each arrangement on perturbed realisations drawn as the
ensembles study draws them (analysis.model.realisations.draw, its spreads and seed), the same
draws for every arrangement (common random numbers), by a statistic of them (the median).
analysis.studies.design.search evaluates and searches; analysis.studies.design.results gathers
the pipeline's runs of the best scenes in both engines.

The exhaustive space: every arrangement of at most ``max_blocks`` blocks. With n_S and n_P
beads and b blocks alternating between the materials, the stiffer material has ceil(b/2) or
floor(b/2) blocks; each material's beads are split into its blocks in C(n - 1, p - 1) ways
(compositions of n into p positive parts), so ``count_block_arrangements`` is a sum of
products of binomials (steel on the wall: the last block is steel). The full space of bead
orders (``count_orders``: C(n_S + n_P - 1, n_P) with steel on the wall, 44 352 165 for
22 + 10) is searched from independent starts, each parallel tempering then a polish by
steepest descent, with block moves a variable-neighbourhood descent
(analysis.studies.design.search).

Work is split into jobs (``jobs``): the exhaustive space in batches of ``exhaustive.batch``
candidates (``000``, ``001``, ...) and one job per start (``anneal_0``, ...), each a
Snakemake job writing results/design/<loading>/batches/<job>.json, merged into one ranking.
"""

import math
from dataclasses import replace
from itertools import combinations

from analysis import paths
from analysis.engines import cost
from analysis.errors import InputError
from analysis.model import chain, limits
from analysis.setup import scenes
from analysis.setup.materials import load_materials
from analysis.setup.scenes import Scene, Section
from analysis.setup.schema import load_validated

SCHEMA = "design.schema.json"
STIFF, SOFT = "S", "P"
ANNEAL = "anneal_"  # job names of annealing starts: anneal_0, anneal_1, ...
# objective -> (outcome key, +1 to minimise / -1 to maximise)
OBJECTIVES = {"wall_peak": ("wall_peak_N", 1.0), "impulse": ("impulse_N_s", 1.0),
              "arrival": ("arrival_time_s", -1.0), "soft_energy": ("soft_energy_J", -1.0)}
MAX_HOURS = 4.0  # a loading's search estimated (one core) to take longer is refused: its jobs
# share the cores, so this is at most a few hours of wall clock
POLISH_STEPS = 5  # descent steps of a start's polish in the cost estimate: 0-4 were taken
# from the tempering's best on the solitary loading (0 with 12 replicas and 3000 sweeps)
DRAW_STREAM = "design"  # the bead-mass draws' stream name: one for every candidate (see module)


# ---- configuration ------------------------------------------------------------------------

def load_config(path=paths.DESIGN_STUDY, scenes_dir=paths.SCENES, materials_path=paths.MATERIALS,
                ensembles_path=paths.ENSEMBLE_STUDY):
    """The validated design study with its scenes and inventory resolved: the file's keys, and
    'stiff' and 'soft' (Sections: material, count, mass), 'yardstick_chains' (label -> the
    chain of that scene), and per loading 'base' (its base scene with the window as duration)
    and, for an ensemble, 'draws' (the ensembles study's spreads and seed)."""
    config = load_validated(path, SCHEMA)
    materials = load_materials(materials_path)
    loadings = {}
    for name, loading in config["loadings"].items():
        key = f"loadings.{name}"
        base = scenes.load(_scene_path(path, f"{key}.base_scene", loading["base_scene"], scenes_dir),
                           materials_path)
        stop = loading["window"]["stop_time"]
        if not scenes.is_whole(stop / base.run.output_interval):
            raise InputError(path, f"{key}.window.stop_time", f"{stop:g} s is not a whole number "
                             f"of the base scene's output intervals of {base.run.output_interval:g} s",
                             "give a multiple of the output interval")
        arrival = limits.wall_arrival_time(chain.build(base))
        if arrival is not None and stop < arrival:  # no pulse at the wall: a peak of 0
            raise InputError(path, f"{key}.window.stop_time", f"{stop:g} s ends before the "
                             f"striker's pulse can reach the wall of the base scene "
                             f"({arrival:.3g} s after impact at the earliest): its wall peak, and "
                             "arrangements' like it, would be 0", f"give several times {arrival:.2g} s")
        t = loading["annealing"]["temperature"]
        if t["final"] > t["initial"]:
            raise InputError(path, f"{key}.annealing.temperature.final", "is above the initial "
                             "temperature", "give final <= initial (the temperature falls)")
        entry = {**loading, "base": base.with_run(duration=stop)}
        if "ensemble" in loading:
            entry["draws"] = load_validated(ensembles_path, "ensembles.schema.json")
        loadings[name] = entry
    first = next(iter(loadings.values()))["base"]
    volume = math.pi * first.bead_diameter**3 / 6.0
    like = {s.material.name: s.mass for s in first.chain}
    items = []
    for i, item in enumerate(config["inventory"]):
        name = item["material"]
        if name not in materials:
            raise InputError(path, f"inventory[{i}].material", f"unknown material '{name}'",
                             f"use one of {', '.join(sorted(materials))}")
        mass = item.get("mass", like.get(name, materials[name].density * volume))
        items.append(Section(material=materials[name], count=item["count"], mass=mass))
    if items[0].material.name == items[1].material.name:
        raise InputError(path, "inventory[1].material", "both entries are the same material",
                         "give two different materials")
    stiff, soft = sorted(items, key=lambda s: -s.material.youngs_modulus)
    if config["steel_on_the_wall"] and stiff.count < 2:
        index = items.index(stiff)
        raise InputError(path, f"inventory[{index}].count", f"{stiff.count} {stiff.material.name} "
                         "bead, which steel_on_the_wall keeps on the wall: no other stiff bead "
                         "is left to arrange", "give at least 2, or steel_on_the_wall: false")
    yardsticks = {label_: scenes.load(_scene_path(path, f"yardsticks.{label_}", stem, scenes_dir),
                                      materials_path).chain
                  for label_, stem in config["yardsticks"].items()}
    out = {**config, "path": str(path), "loadings": loadings, "stiff": stiff, "soft": soft,
           "yardstick_chains": yardsticks}
    for name in loadings:
        hours = search_seconds(out, name) / 3600.0
        if hours > MAX_HOURS:
            raise InputError(path, f"loadings.{name}.exhaustive.max_blocks", f"the search would "
                             f"take about {hours:.3g} h of one core (analysis.engines.cost), over "
                             f"the limit of {MAX_HOURS:g} h", "give fewer blocks, starts, "
                             "replicas, sweeps or realisations, or no polish")
    return out


def check_loading(config: dict, config_path, loading: str, ensemble: bool = False) -> None:
    """Refuse, in one line, a loading the design study does not have (or, with ensemble, one
    judged on single runs)."""
    names = [n for n, spec in config["loadings"].items() if not ensemble or "ensemble" in spec]
    if loading not in names:
        raise InputError(config_path, "--loading", f"no loading {loading!r}"
                         + (" with an ensemble" if ensemble else "") + " in this study",
                         f"use one of {', '.join(names) or '(none)'}")


NO_KICKS = {"count": 0, "moves": 0}


def kicks(annealing: dict) -> dict:
    """An annealing spec's kicks (count, moves): none unless it gives them."""
    return annealing.get("kicks", NO_KICKS)


def search_seconds(config: dict, loading: str) -> float:
    """The estimated reference time of one loading's search on one core (s): every exhaustive
    candidate, every tempering proposal and POLISH_STEPS neighbourhoods of each start's
    polish (about (n_S + n_P)^2 neighbours each: the relocations; the swaps add at most
    n_S n_P; with block moves as many again, a block's every other place), times its
    realisations; repeated arrangements (looked up, not re-run) make it an upper end."""
    spec = config["loadings"][loading]
    n_stiff, n_soft = config["stiff"].count, config["soft"].count
    start = spec["annealing"]
    polish = POLISH_STEPS * (n_stiff + n_soft) ** 2 \
        * (2 if start.get("block_moves", False) else 1)  # neighbourhoods, each about n^2
    candidates = count_block_arrangements(n_stiff, n_soft, spec["exhaustive"]["max_blocks"],
                                          config["steel_on_the_wall"]) \
        + start["starts"] * (start["replicas"] * (start["sweeps"] + 1)
                             + (polish if start["polish"] else 0)
                             + kicks(start)["count"] * polish)
    scene = scene_of(config, loading, STIFF * config["stiff"].count + SOFT * config["soft"].count)
    return candidates * runs_per_candidate(config, loading) * cost.seconds(scene, "reference")


def _scene_path(path, key: str, stem: str, scenes_dir):
    scene_path = paths.scene_file(stem, scenes_dir)
    if not scene_path.exists():
        raise InputError(path, key, f"no scene file {scene_path}",
                         "use a file stem of inputs/scenes/*.yaml")
    return scene_path


def jobs(config: dict) -> dict[str, list[str]]:
    """Per loading, the names of its jobs (module docstring)."""
    n_stiff, n_soft = config["stiff"].count, config["soft"].count
    out = {}
    for loading, spec in config["loadings"].items():
        total = count_block_arrangements(n_stiff, n_soft, spec["exhaustive"]["max_blocks"],
                                         config["steel_on_the_wall"])
        batches = math.ceil(total / spec["exhaustive"]["batch"])
        out[loading] = [f"{b:03d}" for b in range(batches)] + \
            [f"{ANNEAL}{k}" for k in range(spec["annealing"]["starts"])]
    return out


def scene_name(loading: str, which) -> str:
    """design_<loading>_NN for rank NN, design_<loading>_<label> for a yardstick."""
    return f"design_{loading}_{which:02d}" if isinstance(which, int) else f"design_{loading}_{which}"


def loading_of(name: str) -> str:
    """The loading of a written scene's name (loading names have no underscore)."""
    return name.split("_")[1]


def written_names(config: dict) -> dict[str, list[str]]:
    """Per loading, the names of the scenes the search writes: its best, then the yardsticks."""
    return {loading: [scene_name(loading, r) for r in range(1, config["best"] + 1)]
            + [scene_name(loading, label) for label in config["yardsticks"]]
            for loading in config["loadings"]}


# ---- arrangements -------------------------------------------------------------------------

def blocks(order: str) -> list[tuple[str, int]]:
    """The runs of one material, top to bottom: 'SSPS' -> [('S', 2), ('P', 1), ('S', 1)]."""
    out: list[tuple[str, int]] = []
    for letter in order:
        if out and out[-1][0] == letter:
            out[-1] = (letter, out[-1][1] + 1)
        else:
            out.append((letter, 1))
    return out


def label(order: str) -> str:
    """'S8-P5-S6-P5-S8'."""
    return "-".join(f"{m}{n}" for m, n in blocks(order))


def compositions(n: int, parts: int):
    """Every way of writing n as an ordered sum of `parts` positive integers."""
    for cuts in combinations(range(1, n), parts - 1):
        edges = (0, *cuts, n)
        yield tuple(edges[i + 1] - edges[i] for i in range(parts))


def _block_shapes(b: int, steel_on_the_wall: bool):
    """(first material, stiff blocks, soft blocks) of the arrangements of b blocks."""
    for first in (STIFF, SOFT):
        last = first if b % 2 else (SOFT if first == STIFF else STIFF)
        if steel_on_the_wall and last != STIFF:
            continue
        stiff = (b + 1) // 2 if first == STIFF else b // 2
        yield first, stiff, b - stiff


def block_arrangements(n_stiff: int, n_soft: int, max_blocks: int, steel_on_the_wall: bool):
    """Every arrangement of at most max_blocks blocks (using all the beads), as strings."""
    for b in range(1, max_blocks + 1):
        for first, p_stiff, p_soft in _block_shapes(b, steel_on_the_wall):
            if p_stiff < 1 or p_soft < 1 or p_stiff > n_stiff or p_soft > n_soft:
                continue
            for a in compositions(n_stiff, p_stiff):
                for c in compositions(n_soft, p_soft):
                    runs = (a, c) if first == STIFF else (c, a)
                    letters = (first, SOFT if first == STIFF else STIFF)
                    order = []
                    for i in range(b):
                        order.append(letters[i % 2] * runs[i % 2][i // 2])
                    yield "".join(order)


def count_block_arrangements(n_stiff: int, n_soft: int, max_blocks: int,
                             steel_on_the_wall: bool) -> int:
    """The closed form of len(block_arrangements(...)): sum over b of C(n_S-1, p_S-1) C(n_P-1, p_P-1)."""
    total = 0
    for b in range(1, max_blocks + 1):
        for _, p_stiff, p_soft in _block_shapes(b, steel_on_the_wall):
            if p_stiff >= 1 and p_soft >= 1:
                total += math.comb(n_stiff - 1, p_stiff - 1) * math.comb(n_soft - 1, p_soft - 1)
    return total


def count_orders(n_stiff: int, n_soft: int, steel_on_the_wall: bool) -> int:
    """The size of the full space of bead orders."""
    return math.comb(n_stiff + n_soft - 1, n_soft) if steel_on_the_wall else \
        math.comb(n_stiff + n_soft, n_soft)


def sensors_of(order: str) -> dict[str, int]:
    """Bead 4 (top, as the paper's scenes), the middle of each soft block, four beads above
    the wall."""
    n = len(order)
    sensors, bead = {"top": min(4, n)}, 1
    soft = 0
    for material, count in blocks(order):
        if material == SOFT:
            soft += 1
            sensors[f"soft_{soft}"] = bead + count // 2
        bead += count
    sensors["bottom"] = max(1, n - 3)
    return sensors


# ---- scenes -------------------------------------------------------------------------------

def scene_of(config: dict, loading: str, order: str, name: str = "candidate") -> Scene:
    """The loading's base scene with this arrangement's chain: what its scene file loads as."""
    section = {STIFF: config["stiff"], SOFT: config["soft"]}
    chain_ = tuple(Section(material=section[m].material, count=n, mass=section[m].mass)
                   for m, n in blocks(order))
    return with_chain(config, loading, chain_, name, f"Design candidate {label(order)}.")


def with_chain(config: dict, loading: str, chain_, name: str, description: str) -> Scene:
    """The loading's base scene with another chain (its sensors those of sensors_of)."""
    letters = "".join((STIFF if s.material.name == config["stiff"].material.name else SOFT) * s.count
                      for s in chain_)
    return replace(config["loadings"][loading]["base"], name=name, description=description,
                   chain=tuple(chain_), sensors=sensors_of(letters), figures=())


def runs_per_candidate(config: dict, loading: str) -> int:
    """How many runs judge one arrangement under a loading: 1, or its realisations."""
    spec = config["loadings"][loading]
    return spec["ensemble"]["realisations"] if "ensemble" in spec else 1


def models(config: dict, loading: str, scene: Scene) -> list:
    """The runs that judge a scene under a loading (ChainModels): the scene itself, or its
    realisations. (The model is imported here: the study's plan, load_config and jobs, is
    what the Snakefile reads, without numpy.)"""
    from analysis.model import chain, realisations
    spec = config["loadings"][loading]
    if "ensemble" not in spec:
        return [chain.build(scene)]
    return [realisations.draw(scene, r, spec["draws"], stream=DRAW_STREAM)
            for r in range(runs_per_candidate(config, loading))]
