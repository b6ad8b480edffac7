"""The design search (issue 12): arrangements evaluated by the batched reference kernel, the
exhaustive space in batches and simulated annealing in starts, each a job of its own, merged
into one ranking per loading; the best written as scene files (analysis.studies.design.space).

Evaluation: every candidate's runs (one, or a loading's realisations) are integrated by
analysis.engines.batch (the single-chain kernel's arithmetic to the bit) and measured by
analysis.measure.batch_outcomes; an ensemble loading keeps its statistic (e.g. the median)
of each measure over the realisations, and the realisations' wall peaks.

Simulated annealing over the full space of bead orders: moves swap one stiff and one soft
bead (any two positions; these reach every order of the inventory) or, with equal
probability, move one block boundary by one bead (an adjacent swap: the local change of a
block's length, which the exhaustive results show matters most). Metropolis acceptance on
the logarithm of the objective (so a temperature is a relative change), the temperature
falling geometrically; independent starts from random orders (seeds seed, seed + 1, ...);
repeated arrangements are looked up, not re-run. Annealing rather than a genetic algorithm:
the objective is cheap (about 9 ms per solitary candidate per core) but rugged, and single
moves keep the inventory and the constraint exactly, with no repair step.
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
NEAR_BEST_REL = 0.02   # and "come near" within 2 %, the spread of a few block-length changes
LATE_PEAK = 0.9  # a wall peak after this fraction of the window is flagged: the pulse may not
# have reached the wall in full by the window's end, so the judged peak may be low
CHAINS_PER_CALL = 1024  # chains integrated per batched call: bounded memory
MEASURES = ("wall_peak_N", "wall_peak_time_s", "impulse_N_s", "arrival_time_s", "soft_energy_J")
STATISTICS = {"median": np.median, "mean": np.mean, "p90": lambda a: np.quantile(a, 0.9)}


class Evaluator:
    """Measures of arrangements under one loading, each simulated once (batched), in a lookup."""

    def __init__(self, config: dict, loading: str, threads: int | None = None):
        self.config, self.loading, self.threads = config, loading, threads
        self.key, self.sign = OBJECTIVES[config["objective"]]
        ensemble = config["loadings"][loading].get("ensemble")
        self.statistic = ensemble["statistic"] if ensemble else None
        self.values: dict[str, dict] = {}
        self.simulated = self.chain_runs = 0
        self.kernel_s = 0.0

    def __call__(self, orders) -> list[float]:
        """Signed objective (smaller is better) of each order; new ones simulated together."""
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
    beads = np.array([STIFF] * (n_stiff - (1 if steel_on_the_wall else 0)) + [SOFT] * n_soft)
    rng.shuffle(beads)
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


def anneal(config: dict, loading: str, start: int, evaluate: Evaluator) -> dict:
    """One annealing start (seed + start), evaluated one proposal at a time."""
    spec, wall = config["loadings"][loading]["annealing"], config["steel_on_the_wall"]
    rng = np.random.default_rng(spec["seed"] + start)
    current = random_order(rng, config["stiff"].count, config["soft"].count, wall)
    value = evaluate([current])[0]
    best, best_value, accepted = current, value, 0
    t0, t1, steps = spec["temperature"]["initial"], spec["temperature"]["final"], spec["iterations"]
    for it in range(steps):
        t = t0 * (t1 / t0) ** (it / max(1, steps - 1))
        proposal = propose(rng, current, wall)
        new = evaluate([proposal])[0]
        # log of the magnitude: a temperature is a relative change; the sign says the sense
        delta = math.log(abs(new) / abs(value)) * (1.0 if new > 0 else -1.0)
        if delta <= 0.0 or rng.random() < math.exp(-delta / t):
            current, value, accepted = proposal, new, accepted + 1
            if value < best_value:
                best, best_value = current, value
    return {"start": start, "seed": spec["seed"] + start, "best": best,
            "objective": evaluate.sign * best_value, "accepted_moves": accepted,
            "proposals": steps + 1}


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
        record["annealing"] = anneal(config, loading, int(job[len(ANNEAL):]), evaluate)
    else:
        record["kind"] = "exhaustive"
        evaluate(exhaustive_batch(config, loading, int(job)))
    return {**record, "candidates": evaluate.values, "simulated": evaluate.simulated,
            "chain_runs": evaluate.chain_runs, "kernel_s": evaluate.kernel_s,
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
        "annealing": {**{k: v for k, v in spec["annealing"].items()},
                      "starts_best": [{**s, "arrangement": design.label(s["best"])} for s in starts],
                      "same_best": {"tolerance_rel": SAME_BEST_REL, "starts": sum(same)},
                      "near_best": {"tolerance_rel": NEAR_BEST_REL, "starts": sum(near)}},
        "candidates": len(values),
        "simulated": sum(p["simulated"] for p in parts),
        "chain_runs": sum(p["chain_runs"] for p in parts),
        "kernel_s": sum(p["kernel_s"] for p in parts),
        "jobs_wall_clock_s": sum(p["wall_clock_s"] for p in parts),
        "ranking": [{"rank": r, "order": o, "arrangement": design.label(o),
                     "blocks": len(design.blocks(o)), **values[o],
                     "peak_late_in_window": values[o]["wall_peak_time_s"] > LATE_PEAK * window}
                    for r, o in enumerate(ranking[:config["best"]], start=1)],
    }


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
