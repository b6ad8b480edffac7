"""Claims that survive chaos: each chaotic scene, and every scene of a claim that uses one,
run as an ensemble of perturbed realisations in both engines, and those claims decided on
the ensemble.

Three of the shock scenes are chaotic after a few ms (analysis.measure.compare): a 1e-12
change of the striker's speed moves their late wall peak by tens of percent, so one run is
one sample of a distribution. An experiment's striker speed and bead masses vary by far more
than that; the ensemble draws them (inputs/studies/ensembles.yaml):

- the striker's impact speed, scaled by 1 + s N(0, 1) (one draw per realisation, shared by
  all its scenes: one drop, different chains);
- each bead's mass, scaled by 1 + m_material N(0, 1) (drawn per bead and scene; the rest
  state is that of the drawn masses).

Realisation i is the same in both engines (same draws); the reference runs all of them,
LAMMPS the first few, as slim runs that write only the series the ensemble reads (``series``:
the wall force, the striker's contact and the soft sections; checked on the reference's first
realisation, whose measures must be the same from those series alone). Per realisation,
every claim is measured with its own measure (analysis.paper.claims) on that realisation's
runs of its scenes, and its verdict rule says whether it holds. A claim holds on the
ensemble when it holds in at least decisive_fraction of the realisations (of each engine),
fails when it holds in at most 1 - decisive_fraction, and is undecided in between. The two
engines are checked to draw from one distribution by two-sample tests (Mann-Whitney U and
Kolmogorov-Smirnov) on each chaotic scene's wall peak and wall rise time.
"""

from concurrent.futures import ThreadPoolExecutor

import numpy as np

from analysis import runner
from analysis.engines import cost, reference
from analysis.engines.lammps import Series
from analysis.errors import EngineError, InputError
from analysis.measure import metrics, observables
from analysis.measure.runs import MemoryRuns
from analysis.measure.statistics import QUANTILES, quantiles, two_sample
from analysis.model import chain
from analysis.model.realisations import draw
from analysis.paper import claims

# The wall force oscillates too fast for a band of its samples to be read: the bands show its
# envelope, the largest dynamic wall force over a sliding window of this length (s).
ENVELOPE_WINDOW = 50e-6
SOFT = "ptfe"  # the material of the soft sections, whose energy the ensemble follows


def ensemble_scenes(chaotic: set[str], available: set[str]) -> tuple[list[str], list]:
    """The scenes to run as ensembles (the chaotic ones and every scene of a claim that uses
    one) and those claims, from the scenes available."""
    used = [c for c in claims.CLAIMS if set(c.scenes) & chaotic and set(c.scenes) <= available]
    names = set(chaotic) | {s for c in used for s in c.scenes}
    return sorted(names), used


def check_cost(scenes: dict, names: list[str], config: dict, config_path,
               max_hours: float = runner.MAX_HOURS) -> None:
    """Refuse ensembles estimated (analysis.engines.cost) to take longer than max_hours (the
    LAMMPS runs slim: writing their series alone)."""
    hours = sum(config["realisations"] * cost.seconds(scenes[n], "reference")
                + config["lammps_realisations"] * cost.seconds(
                    scenes[n], "lammps", len(series(chain.build(scenes[n])).bodies))
                for n in names) / 3600.0
    if hours > max_hours:
        raise InputError(config_path, "realisations", f"the ensembles of {len(names)} scenes "
                         f"would take about {hours:.3g} h, over the limit of {max_hours:g} h",
                         "give fewer realisations or lammps_realisations")


def scene_measures(model, traj, signals) -> dict:
    """What the ensemble keeps of one run of a scene: the wall peak (N, over every step),
    the wall force's rise time (s), and the series of the dynamic wall force's envelope (N,
    its largest value over ENVELOPE_WINDOW centred on each sample) and of the energy in the
    soft sections (fraction of the striker's energy; NaN without PTFE)."""
    from scipy.ndimage import maximum_filter1d
    t = signals["time_s"].to_numpy()
    wall = signals["wall_N"].to_numpy()
    soft = (observables.soft_energy_fraction(model, signals, SOFT)
            if any(s.material == SOFT for s in model.sections) else np.full(t.size, np.nan))
    window = max(1, round(ENVELOPE_WINDOW / model.scene.run.output_interval))
    return {"wall_peak_N": observables.step_wall_peak(traj)[0],
            "rise_time_s": metrics.rise_time(t, wall),
            "wall_envelope_N": maximum_filter1d(metrics.dynamic(wall), size=window),
            "soft_fraction": soft, "time_s": t}


def series(model) -> Series:
    """What the ensemble reads of a run (scene_measures and the claims that use the chaotic
    scenes), as a slim LAMMPS run writes it: the wall force (the bottom bead's row), the
    striker and bead 1 (late_soft_fraction asks whether the striker has left), and each soft
    section's beads with the bead on either side (its energy: their velocities, and the forces
    and overlaps of its inner and boundary contacts)."""
    bodies = {0, 1}
    for span in model.sections:
        if span.material == SOFT:
            bodies.update(range(span.first_bead - 1, min(span.last_bead + 1, model.n_beads) + 1))
    return Series(tuple(bodies), model.n_bodies)


def measures(models: dict, trajectories: dict, used: list, engine: str) -> tuple[dict, dict]:
    """One realisation's runs of the scenes (name -> model, trajectory): per scene its
    scene_measures, per claim (of used) its values."""
    runs = MemoryRuns()
    for name, model in models.items():
        runs.add(model, trajectories[name], engine)
    return ({name: scene_measures(model, trajectories[name], runs.signals(name, engine))
             for name, model in models.items()},
            {claim.key: claims.measure(claim, runs, engine) for claim in used})


def _same(a, b) -> bool:
    """Nested dicts and tuples of numbers and arrays equal, NaN equal to NaN."""
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, tuple):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return np.array_equal(a, b, equal_nan=True)


def check_series(models: dict, trajectories: dict, used: list, engine: str,
                 full: tuple[dict, dict]) -> None:
    """EngineError unless the measures (full, measures' answer) are the same from the
    series a slim run writes (``series``) alone: what the ensemble reads is all written."""
    slim = measures(models, {n: series(models[n]).keep(t) for n, t in trajectories.items()},
                    used, engine)
    for kind, got, want in zip(("scene", "claim"), slim, full, strict=True):
        wrong = [key for key in want if not _same(got[key], want[key])]
        if wrong:
            raise EngineError(f"the ensemble's {kind} measures of {', '.join(wrong)} read series "
                              "its slim LAMMPS runs do not write; fix: add them to "
                              "analysis.studies.ensembles.study.series")


def run(scenes: dict, used: list, config: dict, engine: str, count: int, simulate,
        workers: int = 1, check: bool = False):
    """count realisations of the scenes (name -> Scene) in one engine, simulate(model) giving
    each trajectory, workers realisations at a time (threads: the reference's kernel runs
    without the GIL, LAMMPS runs are processes of their own; the realisations are independent,
    so the numbers do not depend on the order they finish in): per scene the lists of
    scene_measures, per claim (of used) the list of its values, one per realisation.
    check: check_series on the first realisation."""
    def realisation(i: int) -> tuple[dict, dict]:
        models = {name: draw(scene, i, config) for name, scene in scenes.items()}
        trajectories = {name: simulate(model) for name, model in models.items()}
        found = measures(models, trajectories, used, engine)
        if check and i == 0:
            check_series(models, trajectories, used, engine, found)
        return found

    with ThreadPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(realisation, i) for i in range(count)]
        try:
            found = [f.result() for f in futures]
        except BaseException:
            pool.shutdown(cancel_futures=True)  # the first error ends the ensemble
            raise
    return ({name: [f[0][name] for f in found] for name in scenes},
            {claim.key: [f[1][claim.key] for f in found] for claim in used})


def claim_summary(claim, samples: list[tuple], config: dict) -> dict:
    """A claim on one engine's ensemble: the median and 10-90 % range of each of its numbers,
    the fraction of realisations in which it holds, and the verdict on the ensemble."""
    holds = [claim.verdict(v).startswith("agrees") for v in samples]
    fraction = float(np.mean(holds))
    decisive = config["decisive_fraction"]
    verdict = ("agrees" if fraction >= decisive else
               "does not agree" if fraction <= 1.0 - decisive else "undecided")
    columns = np.asarray(samples, dtype=float).T
    return {"realisations": len(samples), "holds_fraction": fraction, "verdict": verdict,
            "quantiles": [quantiles(c) for c in columns],
            "values": [list(v) for v in samples]}


def band(measures: list[dict], key: str) -> dict:
    """The 10 %, median and 90 % series of one quantity over the realisations."""
    stack = np.array([m[key] for m in measures])
    low, mid, high = np.quantile(stack, QUANTILES, axis=0)
    return {"time_s": measures[0]["time_s"], "low": low, "median": mid, "high": high}


def study(all_scenes: dict, chaotic: set[str], config: dict, lammps=None,
          workers: int = 2) -> tuple[dict, dict]:
    """The ensembles: (the record for ensembles.json, the bands for the figure: per scene
    and engine, band() of the wall force's envelope and the soft-section energy).
    lammps(model, series) runs a model in LAMMPS writing those series (a slim run:
    analysis.runner.lammps_in_scratch); without it, the reference alone."""
    names, used = ensemble_scenes(chaotic, set(all_scenes))
    scenes = {n: all_scenes[n] for n in names}
    engines = {"reference": (config["realisations"], reference.simulate)}
    if lammps is not None and config["lammps_realisations"]:
        engines["lammps"] = (config["lammps_realisations"],
                             lambda model: lammps(model, series(model)))
    results = {e: run(scenes, used, config, e, n, simulate, workers,
                      check=e == "reference" and "lammps" in engines)
               for e, (n, simulate) in engines.items()}
    record = {"config": config, "chaotic": sorted(chaotic), "scenes": {}, "claims": {}}
    bands = {}
    for name in names:
        entry = {}
        for engine, (per_scene, _) in results.items():
            found = per_scene[name]
            entry[engine] = {k: {"values": [m[k] for m in found],
                                 "quantiles": quantiles([m[k] for m in found])}
                             for k in ("wall_peak_N", "rise_time_s")}
            bands[name, engine] = {k: band(found, k) for k in ("wall_envelope_N", "soft_fraction")}
        if len(results) == 2:
            entry["same_distribution"] = {
                k: two_sample(entry["lammps"][k]["values"], entry["reference"][k]["values"])
                for k in ("wall_peak_N", "rise_time_s")}
        record["scenes"][name] = entry
    for claim in used:
        record["claims"][claim.key] = {
            engine: claim_summary(claim, values[claim.key], config)
            for engine, (_, values) in results.items()}
    return record, bands
