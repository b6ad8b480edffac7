"""The design search (issue 12): arrangements evaluated by the batched reference kernel, the
exhaustive space in batches and starts (parallel tempering, then a polish), each a job of its
own, merged into one ranking per loading; the best written as scene files (analysis.studies.design.space).

Evaluation: every candidate's runs (one, or a loading's realisations) are integrated by
analysis.engines.batch (the single-chain kernel's arithmetic to the bit) and measured by
analysis.measure.batch_outcomes; an ensemble loading keeps its statistic (e.g. the median)
of each measure over the realisations, and the realisations' wall peaks.

Each start searches the full space of bead orders by parallel tempering (replica-exchange
Monte Carlo: Swendsen and Wang, Phys. Rev. Lett. 57, 2607 (1986); Geyer 1991; Earl and Deem,
Phys. Chem. Chem. Phys. 7, 3910 (2005)), then polishes its best by steepest descent:
- moves (propose): a block boundary shifted by one bead (an adjacent swap, the local change of
  a block's length), a stiff and a soft bead swapped (any two positions: these alone reach
  every order of the inventory), or one bead taken out and put back elsewhere (a block, or
  the beads between, moved by one), each with probability 1/3; with `block_moves`, a fourth
  kind, a whole block taken out and put back at any other place (merged with a block of its
  material, splitting one of the other, or moved past its neighbours: many single moves at
  once, each of which alone may be uphill), each kind with probability 1/4; every move
  keeps the inventory and the steel on the wall exactly, with no repair step;
- energy: the logarithm of the objective (so a temperature is a relative change);
- replicas at temperatures geometric from `initial` to `final` (ladder), one proposal each
  per sweep, all evaluated in one batched call, Metropolis acceptance at each replica's
  temperature, then exchanges of neighbouring replicas (even pairs on even sweeps, odd on
  odd) accepted with min(1, exp((1/T_hot - 1/T_cold)(E_hot - E_cold))): a replica that
  finds a good basin hot hands it down to the cold ones, which refine it, and the hot ones
  keep the search from freezing in the first basin, as a falling temperature does;
- polish (polish, descend): from the best the replicas found, every order one move away
  evaluated in one batched call and the best taken, until none is better: each start ends on
  a local minimum of the three single moves; with `block_moves`, a variable-neighbourhood
  descent: at that minimum every order one block move away is evaluated too, the best taken
  if lower and the single moves' descent resumed, so the start ends on a minimum of all four
  moves; optionally kicks: a few random moves from the start's best and a polish again, kept
  if lower (iterated local search: Lourenco, Martin and Stuetzle, in Handbook of
  Metaheuristics, 2003).
Independent starts from random orders (seeds seed, seed + 1, ...); repeated arrangements are
looked up, not re-run. A start is deterministic: its seed fixes every proposal and acceptance.
Tempering rather than a genetic algorithm: the objective is cheap (a few ms per solitary
candidate per core) but rugged, and single moves keep the constraints exactly.
"""

import math
import time

import numpy as np

from analysis.errors import InputError
from analysis.measure import auto_timestep, batch_outcomes, observables
from analysis.model import chain
from analysis.studies.design import space as design
from analysis.studies.design.space import ANNEAL, OBJECTIVES, SOFT, STIFF, scene_name

SAME_BEST_REL = 1e-12  # starts "agree" within this: the same arrangement gives bit-equal values;
# distinct arrangements differ by far more than round-off (checked on the ranking's gaps)
NEAR_BEST_REL = 0.01   # and "come near" within 1 %: issue 22's convergence criterion (6 of 8
# solitary starts within 1 % of the best)
LATE_PEAK = 0.9  # a wall peak after this fraction of the window is flagged: the pulse may not
# have reached the wall in full by the window's end, so the judged peak may be low
CHAINS_PER_CALL = 1024  # chains integrated per batched call: bounded memory
MEASURES = ("wall_peak_N", "wall_peak_time_s", "impulse_N_s", "arrival_time_s", "soft_energy_J")
STATISTICS = {"median": np.median, "mean": np.mean, "p90": lambda a: np.quantile(a, 0.9)}


class Evaluator:
    """Measures of arrangements under one loading, each simulated once (batched), in a lookup;
    what the search calls: evaluate(orders) -> signed objectives (sign * objective, smaller is
    better), with steel_on_the_wall the constraint its moves keep. simulated counts the
    arrangements simulated, evaluate_s the time spent on them (models built, the kernel,
    measures), kernel_s the kernel's part."""

    def __init__(self, config: dict, loading: str, threads: int | None = None):
        self.config, self.loading, self.threads = config, loading, threads
        self.key, self.sign = OBJECTIVES[config["objective"]]
        self.steel_on_the_wall = config["steel_on_the_wall"]
        ensemble = config["loadings"][loading].get("ensemble")
        self.statistic = ensemble["statistic"] if ensemble else None
        self.values: dict[str, dict] = {}
        self.simulated = self.chain_runs = 0
        self.kernel_s = self.evaluate_s = 0.0

    def __call__(self, orders) -> list[float]:
        """Signed objective (smaller is better) of each order; new ones simulated together."""
        began = time.perf_counter()
        new = list(dict.fromkeys(o for o in orders if o not in self.values))
        runs = design.runs_per_candidate(self.config, self.loading)
        per_call = max(1, CHAINS_PER_CALL // runs)
        for first in range(0, len(new), per_call):
            part = new[first:first + per_call]
            models = [m for o in part for m in design.models(
                self.config, self.loading, design.scene_of(self.config, self.loading, o))]
            out = batch_outcomes.outcomes(models, soft_material=self.config["soft"].material.name,
                                          threads=self.threads)
            self.simulated += len(part)
            self.chain_runs += len(models)
            self.kernel_s += out.run.wall_clock_s
            arrival = np.where(np.isnan(out.arrival_time_s), out.end_time_s, out.arrival_time_s)
            # never arriving within the window counts as arriving at its end
            columns = {"wall_peak_N": out.wall_peak_N, "wall_peak_time_s": out.wall_peak_time_s,
                       "impulse_N_s": out.impulse_N_s, "arrival_time_s": arrival,
                       "soft_energy_J": out.soft_energy_J}
            for i, order in enumerate(part):
                rows = slice(i * runs, (i + 1) * runs)
                self.values[order] = self._summary({k: c[rows] for k, c in columns.items()})
        self.evaluate_s += time.perf_counter() - began
        return [self.signed(o) for o in orders]

    def _summary(self, runs: dict) -> dict:
        if self.statistic is None:
            return {k: float(v[0]) for k, v in runs.items()}
        stat = STATISTICS[self.statistic]
        return {**{k: float(stat(v)) for k, v in runs.items()},
                "wall_peak_N_realisations": [float(x) for x in runs["wall_peak_N"]]}

    def signed(self, order: str) -> float:
        return self.sign * self.values[order][self.key]


def random_order(rng, n_stiff: int, n_soft: int, steel_on_the_wall: bool) -> str:
    """A uniformly random order of the inventory (the bottom bead stiff when steel must be on
    the wall)."""
    beads = np.array([STIFF] * (n_stiff - (1 if steel_on_the_wall else 0)) + [SOFT] * n_soft)
    rng.shuffle(beads)
    return "".join(beads) + (STIFF if steel_on_the_wall else "")


def energy(signed: float) -> float:
    """What the search's temperatures act on: the logarithm of the objective's magnitude,
    oriented so that smaller is better (signed objectives are positive when minimised and
    negative when maximised), so a temperature is a relative change."""
    return math.log(signed) if signed > 0.0 else -math.log(-signed)


def _swap(order: str, i: int, j: int) -> str:
    beads = list(order)
    beads[i], beads[j] = beads[j], beads[i]
    return "".join(beads)


def _relocate(order: str, i: int, j: int) -> str:
    """The bead at position i taken out and put back at position j (the beads between move
    by one)."""
    beads = list(order)
    beads.insert(j, beads.pop(i))
    return "".join(beads)


def _movable(order: str, steel_on_the_wall: bool) -> int:
    return len(order) - (1 if steel_on_the_wall else 0)


def _move_block(order: str, first: int, length: int, j: int) -> str:
    """The run of `length` beads from position `first` taken out and put back so that it
    starts at position j of what is left (0: on top)."""
    beads = list(order)
    run = beads[first:first + length]
    del beads[first:first + length]
    beads[j:j] = run
    return "".join(beads)


def _block_starts(order: str, movable: int) -> list[tuple[int, int]]:
    """(first position, length) of each block of the movable beads (the bottom bead, when
    steel must be on the wall, is not part of any: it stays)."""
    out, first = [], 0
    for i in range(1, movable + 1):
        if i == movable or order[i] != order[first]:
            out.append((first, i - first))
            first = i
    return out


def propose(rng, order: str, steel_on_the_wall: bool, block_moves: bool = False) -> str:
    """One random move (module docstring), each kind equally likely: a block boundary shifted
    by one bead, a stiff and a soft bead swapped, one bead relocated, and, with block_moves,
    a whole block relocated; the bottom bead stays when steel must be on the wall."""
    movable = _movable(order, steel_on_the_wall)
    kind = rng.integers(4 if block_moves else 3)
    if kind == 0:
        edges = [i for i in range(movable - 1) if order[i] != order[i + 1]]
        i = edges[rng.integers(len(edges))]
        return _swap(order, i, i + 1)
    if kind == 1:
        stiff = [i for i in range(movable) if order[i] == STIFF]
        soft = [i for i in range(movable) if order[i] == SOFT]
        return _swap(order, stiff[rng.integers(len(stiff))], soft[rng.integers(len(soft))])
    if kind == 3:  # a block taken out and put back elsewhere among the movable beads: merged
        # with a block of its material, splitting one of the other, or swapped past neighbours
        runs = _block_starts(order, movable)
        while True:
            first, length = runs[rng.integers(len(runs))]
            moved = _move_block(order, first, length, int(rng.integers(movable - length + 1)))
            if moved != order:
                return moved
    while True:  # a relocation that changes the order (moving a bead within its block does not)
        i, j = (int(x) for x in rng.integers(movable, size=2))
        moved = _relocate(order, i, j)
        if moved != order:
            return moved


def neighbours(order: str, steel_on_the_wall: bool) -> list[str]:
    """Every order one move of propose away (swaps of a stiff and a soft bead, which include
    the boundary shifts, and relocations of one bead), each once, sorted; not the order
    itself."""
    movable = _movable(order, steel_on_the_wall)
    out = {_swap(order, i, j) for i in range(movable) for j in range(movable)
           if order[i] == STIFF and order[j] == SOFT}
    out |= {_relocate(order, i, j) for i in range(movable) for j in range(movable) if i != j}
    out.discard(order)
    return sorted(out)


def block_neighbours(order: str, steel_on_the_wall: bool) -> list[str]:
    """Every order one block move away (a whole block of the movable beads put back at any
    other place), each once, sorted; not the order itself. A block of one bead moved is a
    relocation: those are in neighbours too."""
    movable = _movable(order, steel_on_the_wall)
    out = {_move_block(order, first, length, j)
           for first, length in _block_starts(order, movable)
           for j in range(movable - length + 1)}
    out.discard(order)
    return sorted(out)


def ladder(initial: float, final: float, replicas: int) -> list[float]:
    """The replicas' temperatures, geometric from initial (the hottest) to final; one replica
    runs at final."""
    if replicas == 1:
        return [final]
    return [initial * (final / initial) ** (r / (replicas - 1)) for r in range(replicas)]


def descend(order: str, value: float, evaluate, around=neighbours) -> tuple[str, float, int]:
    """Steepest descent from an order of signed objective `value`: each step evaluates every
    neighbour (around(order, steel_on_the_wall), one batched call) and moves to the best, the
    first in sorted order on a tie, until none is better; returns the local minimum, its value
    and the steps taken. evaluate(orders) gives signed objectives (Evaluator, or any such
    callable)."""
    steps = 0
    while True:
        near = around(order, evaluate.steel_on_the_wall)
        values = evaluate(near)
        i = int(np.argmin(values))  # the first of equal minima
        if values[i] >= value:
            return order, value, steps
        order, value, steps = near[i], values[i], steps + 1


def polish(order: str, value: float, evaluate, block_moves: bool) -> tuple[str, float, int]:
    """The polish: steepest descent over the single moves (neighbours); with block_moves, a
    variable-neighbourhood descent (Hansen and Mladenovic, Eur. J. Oper. Res. 130, 449
    (2001)): at each local minimum of the single moves every block move (block_neighbours)
    is evaluated, the best taken if it is lower and the single moves' descent resumed from
    there, until no single and no block move is better. Returns the minimum, its value and
    the steps taken (of both kinds)."""
    steps = 0
    while True:
        order, value, taken = descend(order, value, evaluate)
        steps += taken
        if not block_moves:
            return order, value, steps
        near = block_neighbours(order, evaluate.steel_on_the_wall)
        values = evaluate(near)
        i = int(np.argmin(values))
        if values[i] >= value:
            return order, value, steps
        order, value, steps = near[i], values[i], steps + 1


def temper(spec: dict, start: int, evaluate, n_stiff: int, n_soft: int) -> dict:
    """One start of the search (module docstring): parallel tempering of spec['replicas']
    replicas from random orders (seed spec['seed'] + start), spec['sweeps'] sweeps of one
    proposal per replica (evaluated together) and one round of exchanges between neighbouring
    temperatures, then, with spec['polish'], steepest descent from the best found, and, with
    spec['kicks'] (count, moves), that many times: `moves` random moves from the start's best
    and a descent from there, kept if it ends lower (iterated local search). The signed
    objectives are evaluate's (smaller is better); returns the start's record (tempered_sweep:
    the sweep whose proposal was the tempering's best, 0 for one of the random first orders).
    With spec['block_moves'] the proposals include block moves and the polish is the
    variable-neighbourhood descent (polish)."""
    wall = evaluate.steel_on_the_wall
    blocky = spec.get("block_moves", False)
    rng = np.random.default_rng(spec["seed"] + start)
    temperatures = ladder(spec["temperature"]["initial"], spec["temperature"]["final"],
                          spec["replicas"])
    states = [random_order(rng, n_stiff, n_soft, wall) for _ in temperatures]
    values = list(evaluate(states))
    first = int(np.argmin(values))
    best, best_value = states[first], values[first]
    accepted = exchanged = found_at = 0
    for sweep in range(spec["sweeps"]):
        proposals = [propose(rng, s, wall, blocky) for s in states]
        for r, (new, t) in enumerate(zip(evaluate(proposals), temperatures, strict=True)):
            delta = energy(new) - energy(values[r])
            if delta <= 0.0 or rng.random() < math.exp(-delta / t):
                states[r], values[r], accepted = proposals[r], new, accepted + 1
                if new < best_value:
                    best, best_value, found_at = proposals[r], new, sweep + 1
        for r in range(sweep % 2, len(temperatures) - 1, 2):  # even pairs, then odd pairs
            hot, cold = temperatures[r], temperatures[r + 1]
            exponent = (1.0 / hot - 1.0 / cold) * (energy(values[r]) - energy(values[r + 1]))
            if exponent >= 0.0 or rng.random() < math.exp(exponent):
                states[r], states[r + 1] = states[r + 1], states[r]
                values[r], values[r + 1] = values[r + 1], values[r]
                exchanged += 1
    tempered, tempered_value, steps = best, best_value, 0
    if spec["polish"]:
        best, best_value, steps = polish(best, best_value, evaluate, blocky)
    kicks = design.kicks(spec)
    improved = 0
    for _ in range(kicks["count"]):  # iterated local search from the start's best
        kicked = best
        for _ in range(kicks["moves"]):
            kicked = propose(rng, kicked, wall, blocky)
        found, value, taken = polish(kicked, evaluate([kicked])[0], evaluate, blocky)
        steps += taken
        if value < best_value:
            best, best_value, improved = found, value, improved + 1
    return {"start": start, "seed": spec["seed"] + start, "best": best, "signed": best_value,
            "tempered": tempered, "tempered_signed": tempered_value, "polish_steps": steps,
            "kicks_improved": improved, "accepted_moves": accepted, "exchanges": exchanged,
            "tempered_sweep": found_at,
            "proposals": len(temperatures) * (spec["sweeps"] + 1)}


def exhaustive_batch(config: dict, loading: str, batch: int) -> list[str]:
    """The arrangements of one exhaustive batch (design.jobs), in the enumeration's order."""
    spec = config["loadings"][loading]["exhaustive"]
    size = spec["batch"]
    space = design.block_arrangements(config["stiff"].count, config["soft"].count,
                                      spec["max_blocks"], config["steel_on_the_wall"])
    return [o for i, o in enumerate(space) if batch * size <= i < (batch + 1) * size]


def run_job(config: dict, loading: str, job: str, threads: int | None = None) -> dict:
    """One job of design.jobs (a name it lists): its candidates' measures (the part file's
    record)."""
    began = time.perf_counter()
    evaluate = Evaluator(config, loading, threads)
    record = {"loading": loading, "job": job}
    if job.startswith(ANNEAL):
        record["kind"] = "annealing"
        started = temper(config["loadings"][loading]["annealing"], int(job[len(ANNEAL):]),
                         evaluate, config["stiff"].count, config["soft"].count)
        record["annealing"] = {**started, "objective": evaluate.sign * started["signed"]}
    else:
        record["kind"] = "exhaustive"
        evaluate(exhaustive_batch(config, loading, int(job)))
    return {**record, "candidates": evaluate.values, "simulated": evaluate.simulated,
            "chain_runs": evaluate.chain_runs, "kernel_s": evaluate.kernel_s,
            "evaluate_s": evaluate.evaluate_s,
            "wall_clock_s": time.perf_counter() - began}


# ---- the merged ranking -------------------------------------------------------------------

def merge(config: dict, loading: str, parts: list[dict]) -> dict:
    """One loading's jobs merged: every candidate's measures, the ranking and the search's
    figures (space, annealing starts, counts)."""
    key, sign = OBJECTIVES[config["objective"]]
    parts = [p for p in parts if p["loading"] == loading]
    expected = set(design.jobs(config)[loading])
    found = {p["job"] for p in parts}
    if found != expected:
        raise InputError(config["path"], "--parts", f"loading {loading}: jobs "
                         f"{', '.join(sorted(expected - found)) or 'none'} missing, "
                         f"{', '.join(sorted(found - expected)) or 'none'} not of this study",
                         "give every job's file of this study (design.jobs)")
    values: dict[str, dict] = {}
    for part in parts:
        values.update(part["candidates"])
    ranking = sorted(values, key=lambda o: (sign * values[o][key], o))
    spec = config["loadings"][loading]
    n_stiff, n_soft, wall = config["stiff"].count, config["soft"].count, config["steel_on_the_wall"]
    exhaustive = [o for p in parts if p["kind"] == "exhaustive" for o in p["candidates"]]
    best_exhaustive = min(exhaustive, key=lambda o: (sign * values[o][key], o)) if exhaustive else None
    window = spec["base"].run.duration
    starts = sorted((p["annealing"] for p in parts if p["kind"] == "annealing"),
                    key=lambda s: s["start"])
    overall = sign * values[ranking[0]][key]
    same = [abs(sign * s["objective"] - overall) <= SAME_BEST_REL * abs(overall) for s in starts]
    near = [abs(sign * s["objective"] - overall) <= NEAR_BEST_REL * abs(overall) for s in starts]
    return {
        "loading": loading, "base_scene": spec["base_scene"], "window_s": window,
        "timestep_s": spec["base"].run.timestep, "ensemble": spec.get("ensemble"),
        "objective": config["objective"], "sense": "minimise" if sign > 0 else "maximise",
        "space": {"orders": design.count_orders(n_stiff, n_soft, wall),
                  "exhaustive": {"max_blocks": spec["exhaustive"]["max_blocks"],
                                 "candidates": len(exhaustive),
                                 "closed_form": design.count_block_arrangements(
                                     n_stiff, n_soft, spec["exhaustive"]["max_blocks"], wall),
                                 "best": design.label(best_exhaustive) if best_exhaustive else None,
                                 "best_values": values.get(best_exhaustive),
                                 "late_peaks": sum(values[o]["wall_peak_time_s"] > LATE_PEAK * window
                                                   for o in exhaustive)}},
        "annealing": {**spec["annealing"],
                      "starts_best": [{**s, "arrangement": design.label(s["best"])} for s in starts],
                      "same_best": {"tolerance_rel": SAME_BEST_REL, "starts": sum(same)},
                      "near_best": {"tolerance_rel": NEAR_BEST_REL, "starts": sum(near)},
                      "spread": start_spread(starts, overall, sign)},
        "candidates": len(values),
        "simulated": sum(p["simulated"] for p in parts),
        "chain_runs": sum(p["chain_runs"] for p in parts),
        "kernel_s": sum(p["kernel_s"] for p in parts),
        "evaluate_s": sum(p["evaluate_s"] for p in parts),
        "jobs_wall_clock_s": sum(p["wall_clock_s"] for p in parts),
        "candidates_per_s": throughput(parts),
        "ranking": [{"rank": r, "order": o, "arrangement": design.label(o),
                     "blocks": len(design.blocks(o)), **values[o],
                     "peak_late_in_window": values[o]["wall_peak_time_s"] > LATE_PEAK * window}
                    for r, o in enumerate(ranking[:config["best"]], start=1)],
    }


def start_spread(starts: list[dict], overall_signed: float, sign: float) -> dict | None:
    """Where the starts ended: the lowest and highest objective (as judged, not signed) and
    each start's excess over the overall best, relative (0 for a start on the best); None
    without starts."""
    if not starts:
        return None
    ends = [s["objective"] for s in starts]
    excess = [(sign * e - overall_signed) / abs(overall_signed) for e in ends]
    return {"lowest": min(ends), "highest": max(ends), "best": sign * overall_signed,
            "excess_rel": excess, "largest_excess_rel": max(excess)}


def throughput(parts: list[dict]) -> dict:
    """Candidates simulated per second of one core's evaluation (models built, the batched
    kernel, measures; the jobs run on one thread each unless given more), per second of the
    kernel alone, and chain runs per kernel second, over the given jobs."""
    simulated = sum(p["simulated"] for p in parts)
    runs = sum(p["chain_runs"] for p in parts)
    evaluate_s = sum(p["evaluate_s"] for p in parts)
    kernel_s = sum(p["kernel_s"] for p in parts)
    return {"evaluation": simulated / evaluate_s if evaluate_s else None,
            "kernel": simulated / kernel_s if kernel_s else None,
            "chain_runs_per_kernel_s": runs / kernel_s if kernel_s else None}


def written_scenes(config: dict, loading: str, merged: dict) -> dict:
    """The scenes to write for one loading (name -> (Scene at the search's timestep, rank or
    None)): the best arrangements and the yardsticks (the chains of the scenes the study
    names)."""
    out = {}
    for row in merged["ranking"]:
        name = scene_name(loading, row["rank"])
        out[name] = (design.with_chain(
            config, loading, design.scene_of(config, loading, row["order"]).chain, name,
            f"Design search ({config['path']}) under the {loading} loading, rank {row['rank']}: "
            f"{row['arrangement']} ({config['objective']})."), row["rank"])
    for label, chain_ in config["yardstick_chains"].items():
        name = scene_name(loading, label)
        out[name] = (design.with_chain(config, loading, chain_, name,
                                       f"Design yardstick {label} under the {loading} loading."),
                     None)
    return out


def recommended(scene, tolerance: float) -> dict:
    """The timestep the accuracy study's error model recommends, verified on the scene
    (auto_timestep.verified_timestep); a scene that cannot be verified (a chaotic one) keeps
    its base scene's timestep, the study's choice for that loading."""
    check = auto_timestep.verified_timestep(chain.build(scene), tolerance)
    use = check["timestep_s"] if check["verified"] else scene.run.timestep
    return {**check, "used_timestep_s": use, "tolerance": tolerance}


def reproduces(config: dict, loading: str, scene, merged_values: dict | None) -> bool | None:
    """Whether the written scene, at the search's timestep, gives the search's wall peak to
    the bit (its first realisation for an ensemble loading; reference single-chain kernel)."""
    if merged_values is None:
        return None
    from analysis.engines import reference
    model = design.models(config, loading, scene)[0]
    peak = observables.step_wall_peak(reference.simulate(model, keep_trajectory=False))[0]
    expected = merged_values.get("wall_peak_N_realisations", [merged_values["wall_peak_N"]])[0]
    return peak == expected
