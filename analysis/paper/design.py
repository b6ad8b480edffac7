"""The design search (issue 12, item 2, solitary loading): the arrangements of a fixed
inventory of beads of two materials, searched for the best protector.

An arrangement is the chain's bead order, top to bottom, as a string of material letters
(``"S"`` for the inventory's stiffer material, ``"P"`` for the other), or equivalently its
blocks, the runs of one material (``S8-P5-S6-P5-S8`` is the paper's double container). Every
candidate is judged as the scene file of that arrangement would be: the base scene
(inputs/studies/design.yaml: striker, drop height, gravity, added force, wall, timestep) with
a new ``chain`` of analysis.setup.scenes.Section and the run's duration set to the judging
window, built by analysis.model.chain.build, integrated by the batched reference kernel
(analysis.engines.batch, the single-chain kernel's arithmetic to the bit) and measured by
analysis.measure.batch_outcomes.

Two searches:

(a) exhaustive: every arrangement of at most ``max_blocks`` blocks. With n_S and n_P beads
    and b blocks alternating between the materials, the stiffer material has ceil(b/2) or
    floor(b/2) blocks; each material's beads are split into its blocks in C(n - 1, p - 1)
    ways (compositions of n into p positive parts), so ``count_block_arrangements`` is a
    sum of products of binomials (steel on the wall: the last block is steel).
(b) simulated annealing over the full space of bead orders (C(n_S + n_P - 1, n_P) with steel
    on the wall: 44 352 165 for 22 + 10, out of reach of enumeration). Moves: swap one
    stiff and one soft bead (any two positions; these reach every order of the inventory)
    or, with equal probability, move one block boundary by one bead (an adjacent swap: the
    local change of a block's length, which the exhaustive results show matters most).
    Metropolis acceptance on the logarithm of the objective (so a temperature is a relative
    change), the temperature falling geometrically; several independent starts from random
    orders, their proposals evaluated together in one batched call per iteration; repeated
    arrangements are looked up, not re-run. Annealing rather than a genetic algorithm: the
    objective is cheap (about 5 ms per candidate per core) but rugged, and single moves keep
    the inventory and the constraint exactly, with no repair step.
"""

import math
import time
from dataclasses import replace
from itertools import combinations

import numpy as np
import yaml

from analysis import paths
from analysis.errors import InputError
from analysis.measure import batch_outcomes, observables
from analysis.model import chain
from analysis.setup import scenes
from analysis.setup.materials import load_materials
from analysis.setup.scenes import Scene, Section
from analysis.setup.schema import load_validated

SCHEMA = "design.schema.json"
STIFF, SOFT = "S", "P"
# objective -> (Outcomes attribute, +1 to minimise / -1 to maximise)
OBJECTIVES = {"wall_peak": ("wall_peak_N", 1.0), "impulse": ("impulse_N_s", 1.0),
              "arrival": ("arrival_time_s", -1.0), "soft_energy": ("soft_energy_J", -1.0)}
SAME_BEST_REL = 1e-12  # starts "agree" within this: the same arrangement gives bit-equal values;
# distinct arrangements differ by far more than round-off (checked on the ranking's gaps)
NEAR_BEST_REL = 0.02   # and "come near" within 2 %, the spread of a few block-length changes
LATE_PEAK = 0.9  # a wall peak after this fraction of the window is flagged: the pulse may not
# have reached the wall in full by the window's end, so the judged peak may be low


# ---- configuration ------------------------------------------------------------------------

def load_config(path=paths.DESIGN_STUDY, scenes_dir=paths.SCENES, materials_path=paths.MATERIALS):
    """The validated design study with its base scene and inventory resolved: a dict with
    'base' (Scene), 'stiff' and 'soft' (Section-like (material, count, mass))."""
    config = load_validated(path, SCHEMA)
    scene_path = paths.scene_file(config["base_scene"], scenes_dir)
    if not scene_path.exists():
        raise InputError(path, "base_scene", f"no scene file {scene_path}",
                         "use a file stem of inputs/scenes/*.yaml")
    base = scenes.load(scene_path, materials_path)
    materials = load_materials(materials_path)
    volume = math.pi * base.bead_diameter**3 / 6.0
    like = {s.material.name: s.mass for s in base.chain}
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
    stop = config["window"]["stop_time"]
    run = base.run
    if not scenes.is_whole(stop / run.output_interval):
        raise InputError(path, "window.stop_time", f"{stop:g} s is not a whole number of the "
                         f"base scene's output intervals of {run.output_interval:g} s",
                         "give a multiple of the output interval")
    t = config["annealing"]["temperature"]
    if t["final"] > t["initial"]:
        raise InputError(path, "annealing.temperature.final", "is above the initial temperature",
                         "give final <= initial (the temperature falls)")
    return {**config, "path": str(path), "base": base.with_run(duration=stop), "stiff": stiff,
            "soft": soft}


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


def scene_of(config: dict, order: str, name: str = "candidate") -> Scene:
    """The base scene with this arrangement's chain: what the written scene file loads as."""
    section = {STIFF: config["stiff"], SOFT: config["soft"]}
    chain_ = tuple(Section(material=section[m].material, count=n, mass=section[m].mass)
                   for m, n in blocks(order))
    base = config["base"]
    return replace(base, name=name, description=f"Design candidate {label(order)}.",
                   chain=chain_, sensors=sensors_of(order), figures=())


# ---- evaluation ---------------------------------------------------------------------------

class Evaluator:
    """Objective values of arrangements, each simulated once (batched), in a lookup."""

    def __init__(self, config: dict, threads: int | None = None):
        self.config, self.threads = config, threads
        self.attribute, self.sign = OBJECTIVES[config["objective"]]
        self.values: dict[str, dict] = {}
        self.simulated = 0
        self.kernel_s = 0.0

    def __call__(self, orders) -> list[float]:
        """Signed objective (smaller is better) of each order; new ones simulated together."""
        new = list(dict.fromkeys(o for o in orders if o not in self.values))
        for first in range(0, len(new), 256):  # bounded memory per call
            part = new[first:first + 256]
            models = [chain.build(scene_of(self.config, o)) for o in part]
            out = batch_outcomes.outcomes(models, soft_material=self.config["soft"].material.name,
                                          threads=self.threads)
            self.simulated += len(part)
            self.kernel_s += out.run.wall_clock_s
            for i, order in enumerate(part):
                arrival = out.arrival_time_s[i]
                self.values[order] = {
                    "wall_peak_N": float(out.wall_peak_N[i]),
                    "wall_peak_time_s": float(out.wall_peak_time_s[i]),
                    "impulse_N_s": float(out.impulse_N_s[i]),
                    # never arriving within the window counts as arriving at its end
                    "arrival_time_s": float(out.end_time_s if np.isnan(arrival) else arrival),
                    "soft_energy_J": float(out.soft_energy_J[i])}
        return [self.sign * self.values[o][self.attribute] for o in orders]

    def ranking(self) -> list[str]:
        return sorted(self.values, key=lambda o: (self.sign * self.values[o][self.attribute], o))


def random_order(rng, n_stiff: int, n_soft: int, steel_on_the_wall: bool) -> str:
    free = n_stiff + n_soft - (1 if steel_on_the_wall else 0)
    beads = np.array([STIFF] * (n_stiff - (1 if steel_on_the_wall else 0)) + [SOFT] * n_soft)
    rng.shuffle(beads)
    assert len(beads) == free
    return "".join(beads) + (STIFF if steel_on_the_wall else "")


def propose(rng, order: str, steel_on_the_wall: bool) -> str:
    """One move (module docstring): a boundary shift or a stiff-soft swap; the bottom bead
    stays when steel must be on the wall."""
    beads = list(order)
    movable = len(beads) - (1 if steel_on_the_wall else 0)
    if rng.random() < 0.5:
        edges = [i for i in range(movable - 1) if beads[i] != beads[i + 1]]
        i = edges[rng.integers(len(edges))]
        beads[i], beads[i + 1] = beads[i + 1], beads[i]
    else:
        stiff = [i for i in range(movable) if beads[i] == STIFF]
        soft = [i for i in range(movable) if beads[i] == SOFT]
        i, j = stiff[rng.integers(len(stiff))], soft[rng.integers(len(soft))]
        beads[i], beads[j] = beads[j], beads[i]
    return "".join(beads)


def anneal(config: dict, evaluate: Evaluator) -> dict:
    """The annealing's starts, run side by side (one batched call per iteration)."""
    spec, wall = config["annealing"], config["steel_on_the_wall"]
    n_stiff, n_soft = config["stiff"].count, config["soft"].count
    rngs = [np.random.default_rng(spec["seed"] + k) for k in range(spec["starts"])]
    current = [random_order(r, n_stiff, n_soft, wall) for r in rngs]
    value = evaluate(current)
    best, best_value = list(current), list(value)
    t0, t1, steps = spec["temperature"]["initial"], spec["temperature"]["final"], spec["iterations"]
    accepted = [0] * len(rngs)
    for it in range(steps):
        t = t0 * (t1 / t0) ** (it / max(1, steps - 1))
        proposals = [propose(r, o, wall) for r, o in zip(rngs, current, strict=True)]
        new = evaluate(proposals)
        for k, r in enumerate(rngs):
            # log of the magnitude: a temperature is a relative change; the sign says the sense
            delta = math.log(abs(new[k]) / abs(value[k])) * (1.0 if new[k] > 0 else -1.0)
            if delta <= 0.0 or r.random() < math.exp(-delta / t):
                current[k], value[k] = proposals[k], new[k]
                accepted[k] += 1
                if value[k] < best_value[k]:
                    best[k], best_value[k] = current[k], value[k]
    return {"best": best, "best_signed": best_value, "accepted": accepted}


# ---- the study ----------------------------------------------------------------------------

def verify(config: dict, order: str, scene_path, expected_peak: float) -> dict:
    """Re-run a written scene file with the ordinary reference engine: its wall peak against
    the search's."""
    from analysis.engines import reference
    traj = reference.simulate(chain.build(scenes.load(scene_path)), keep_trajectory=False)
    peak = observables.step_wall_peak(traj)[0]
    return {"scene": str(scene_path), "search_wall_peak_N": expected_peak,
            "reference_wall_peak_N": peak,
            "relative_difference": abs(peak - expected_peak) / expected_peak}


def scene_yaml(config: dict, order: str, name: str, rank: int, value: dict) -> str:
    """The scene file of an arrangement, in the keys of inputs/schemas/scene.schema.json."""
    scene = scene_of(config, order, name)
    base = config["base"]
    striker = {"material": base.striker.material.name, "mass": base.striker.mass}
    if base.striker.drop_height is not None:
        striker["drop_height"] = base.striker.drop_height
    else:
        striker["velocity"] = base.striker.velocity
    if base.striker.tip_radius is not None:
        striker["tip_radius"] = base.striker.tip_radius
    data = {"name": name,
            "description": (f"Design search (inputs/studies/design.yaml) rank {rank}: {label(order)}, "
                            f"{config['objective']}; search wall peak {value['wall_peak_N']!r} N over "
                            f"{base.run.duration:g} s. Base scene {config['base_scene']}."),
            "bead_diameter": base.bead_diameter,
            "chain": [{"material": s.material.name, "count": s.count, "mass": s.mass}
                      for s in scene.chain],
            "striker": striker}
    if base.wall is not None:
        data["wall"] = {"material": base.wall.name}
    if base.gravity is not None:
        data["gravity"] = base.gravity
    if base.added_force is not None:
        data["added_force"] = {"beads": list(base.added_force.beads),
                               "force": base.added_force.force}
    data["sensors"] = scene.sensors
    data["run"] = {"duration": base.run.duration, "timestep": base.run.timestep,
                   "output_interval": base.run.output_interval}
    return yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)


def study(config: dict, out_dir, threads: int | None = None) -> dict:
    """Both searches, the best arrangements written as scene files in out_dir and verified;
    returns the JSON-able record (design.json)."""
    from pathlib import Path

    from analysis.files import write_text
    began = time.perf_counter()
    out_dir = Path(out_dir)
    wall = config["steel_on_the_wall"]
    n_stiff, n_soft = config["stiff"].count, config["soft"].count
    evaluate = Evaluator(config, threads)

    reference_orders = {}
    for name in ("double_container_solitary", "uniform_steel_solitary"):
        # the paper's arrangements, when the inventory is theirs, as yardsticks
        path = paths.scene_file(name)
        if path.exists():
            sc = scenes.load(path)
            order = "".join((STIFF if s.material.name == config["stiff"].material.name else SOFT)
                            * s.count for s in sc.chain)
            if order.count(STIFF) == n_stiff and order.count(SOFT) == n_soft:
                reference_orders[name] = order

    start = time.perf_counter()
    max_blocks = config["exhaustive"]["max_blocks"]
    space = list(block_arrangements(n_stiff, n_soft, max_blocks, wall))
    evaluate(space + list(reference_orders.values()))
    exhaustive_s = time.perf_counter() - start
    signed = [evaluate.sign * evaluate.values[o][evaluate.attribute] for o in space]
    exhaustive_best = space[int(np.argmin(signed))] if space else None

    start, before = time.perf_counter(), evaluate.simulated
    annealed = anneal(config, evaluate)
    anneal_s, anneal_new = time.perf_counter() - start, evaluate.simulated - before
    spec = config["annealing"]
    proposals = spec["starts"] * (spec["iterations"] + 1)
    overall = min(annealed["best_signed"])
    same = [abs(v - overall) <= SAME_BEST_REL * abs(overall) for v in annealed["best_signed"]]
    near = [abs(v - overall) <= NEAR_BEST_REL * abs(overall) for v in annealed["best_signed"]]

    ranking = evaluate.ranking()[:config["best"]]
    window = config["base"].run.duration
    out_dir.mkdir(parents=True, exist_ok=True)
    best = []
    for rank, order in enumerate(ranking, start=1):
        name = f"design_{rank:02d}"
        value = evaluate.values[order]
        path = out_dir / f"{name}.yaml"
        write_text(path, scene_yaml(config, order, name, rank, value))
        check = verify(config, order, path, value["wall_peak_N"])
        best.append({"rank": rank, "name": name, "arrangement": label(order), "order": order,
                     "blocks": len(blocks(order)), **value,
                     "peak_late_in_window": value["wall_peak_time_s"] > LATE_PEAK * window,
                     "verification": check})
    verified = all(b["verification"]["relative_difference"] <= 1e-12 for b in best)

    yardsticks = {name: {"arrangement": label(o), **evaluate.values[o]}
                  for name, o in reference_orders.items()}
    return {
        "config": config["path"], "base_scene": config["base_scene"],
        "inventory": {config["stiff"].material.name: n_stiff, config["soft"].material.name: n_soft},
        "objective": config["objective"], "sense": "minimise" if evaluate.sign > 0 else "maximise",
        "steel_on_the_wall": wall, "window_s": config["base"].run.duration,
        "timestep_s": config["base"].run.timestep,
        "space": {
            "orders": count_orders(n_stiff, n_soft, wall),
            "exhaustive": {"description": f"every arrangement of at most {max_blocks} blocks",
                           "max_blocks": max_blocks, "candidates": len(space),
                           "closed_form": count_block_arrangements(n_stiff, n_soft, max_blocks, wall),
                           "best": label(exhaustive_best) if exhaustive_best else None,
                           "best_values": evaluate.values.get(exhaustive_best),
                           "late_peaks": sum(evaluate.values[o]["wall_peak_time_s"]
                                             > LATE_PEAK * config["base"].run.duration
                                             for o in space),
                           "wall_clock_s": exhaustive_s}},
        "annealing": {**spec, "proposals": proposals, "new_candidates_simulated": anneal_new,
                      "wall_clock_s": anneal_s,
                      "starts_best": [{"arrangement": label(o), "objective": evaluate.sign * v,
                                       "accepted_moves": a}
                                      for o, v, a in zip(annealed["best"], annealed["best_signed"],
                                                         annealed["accepted"], strict=True)],
                      "same_best": {"tolerance_rel": SAME_BEST_REL, "starts": sum(same)},
                      "near_best": {"tolerance_rel": NEAR_BEST_REL, "starts": sum(near)}},
        "candidates_simulated": evaluate.simulated,
        "kernel_s": evaluate.kernel_s,
        "yardsticks": yardsticks,
        "best": best,
        "verified": verified,
        "wall_clock_s": time.perf_counter() - began,
    }
