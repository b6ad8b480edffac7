"""The design study's verdict (issue 12, items 3 and 5): the best scenes of the search
(analysis.studies.design.search) as the normal pipeline ran them in both engines, ranked, with
their reductions against the yardsticks, and a paragraph written from the numbers.

A loading without an ensemble is judged, in each engine, on the scene's run (its step wall
peak and the rest of its summary), and the two engines' agreement is the scene's comparison
(analysis.measure.compare). An ensemble loading (the shock) is judged on realisations
(``ensemble``): the reference runs all of the loading's realisations (the batched kernel,
which is the single-chain kernel to the bit), LAMMPS the first ``lammps_realisations`` of
them with the same draws; each engine's statistic (the median) of the wall peak is its value,
and two-sample tests say whether the engines draw from one distribution.
"""

import numpy as np

from analysis.engines import ENGINES
from analysis.measure import batch_outcomes, observables, statistics
from analysis.studies.design import space as design
from analysis.studies.design.search import STATISTICS
from analysis.studies.design.space import scene_name

ENSEMBLE_SAMPLES = 100  # output samples of a LAMMPS realisation at most: its wall peak is tracked
# over every step whatever the output interval, and writing and reading 10^4 dump frames of
# every contact took half of each run's 7 s
AGREE_REL = 1e-6  # the engines "agree" on a scene's wall peak up to its horizon within this:
# both integrate the same equations at the same timestep, so only round-off (1e-12 to 1e-10 on
# the paper's scenes) parts them before the horizon
P_REJECT = 0.05  # an ensemble's engines draw from one distribution unless a two-sample test's
# p-value is at most this


def ensemble(config: dict, loading: str, scene, lammps) -> dict:
    """The realisations of a scene under an ensemble loading in both engines (module
    docstring); lammps(model) runs one model in LAMMPS and returns its trajectory."""
    spec = config["loadings"][loading]["ensemble"]
    models = design.models(config, loading, scene)
    out = batch_outcomes.outcomes(models, soft_material=config["soft"].material.name)
    reference = [float(x) for x in out.wall_peak_N]
    coarse = design.models(config, loading, scene.with_run(output_interval=coarse_interval(scene.run)))
    lmp = [float(observables.step_wall_peak(lammps(m))[0])
           for m in coarse[:spec["lammps_realisations"]]]
    stat = STATISTICS[spec["statistic"]]
    record = {"scene": scene.name, "statistic": spec["statistic"],
              "reference": {"wall_peak_N": reference, "statistic_N": float(stat(reference)),
                            "quantiles_N": statistics.quantiles(reference),
                            # over the realisations LAMMPS ran, for a like-for-like comparison
                            "statistic_on_lammps_realisations_N":
                                float(stat(reference[:len(lmp)])) if lmp else None},
              "lammps": {"wall_peak_N": lmp, "statistic_N": float(stat(lmp)) if lmp else None},
              # the same realisations in both engines: paired differences say how far they part
              "paired_relative_difference": [abs(a - b) / b for a, b in
                                             zip(lmp, reference[:len(lmp)], strict=True)]}
    if len(lmp) >= 2:
        record["same_distribution"] = statistics.two_sample(lmp, reference)
    return record


def coarse_interval(run) -> float:
    """The largest multiple of the run's output interval that divides its duration into at
    least ENSEMBLE_SAMPLES intervals (the run's own interval when it has fewer)."""
    intervals = round(run.duration / run.output_interval)
    k = max([d for d in range(1, intervals // ENSEMBLE_SAMPLES + 1) if intervals % d == 0], default=1)
    return run.output_interval * k


def engine_values(results, name: str, ensemble_record: dict | None) -> dict:
    """A written scene's wall peak in each engine and what their agreement was judged on.

    A single run: ``agree_to_horizon``, the wall peaks up to the predictability horizon
    (analysis.measure.compare) within AGREE_REL, beside ``whole_run_difference``, which after
    the horizon of a chaotic scene may be anything; ``parted_after_horizon`` when they agree to
    the horizon and not over the whole run (so at least one engine's peak comes after it: both
    peaks before it would be the peaks up to it), and ``reference_peak_past_horizon`` when the
    reference's peak does. Either way that peak is one sample of a chaotic evolution, which
    neither engine can vouch for. An ensemble: ``agree_in_distribution``, no two-sample test
    rejecting one distribution (a p-value at most P_REJECT; None without a test: fewer than
    two LAMMPS realisations), beside ``statistic_difference``, of the engines' statistics on
    the same realisations."""
    comparison = results.comparison(name)
    horizon = comparison["predictability_horizon_s"]
    common = {"chaotic": comparison["chaotic"], "predictability_horizon_s": horizon,
              "relative_difference_within_horizon":
                  comparison["wall_peak_within_horizon_relative_difference"]}
    if ensemble_record is None:
        summaries = {e: results.summary(name, e) for e in ENGINES}
        agree = common["relative_difference_within_horizon"] <= AGREE_REL
        whole = comparison["wall_peak_relative_difference"]
        return {**{f"{e}_wall_peak_N": summaries[e]["wall_peak_N"] for e in ENGINES},
                **common,
                "whole_run_difference": whole,
                "agree_to_horizon": agree,
                "parted_after_horizon": agree and whole > AGREE_REL,
                "wall_peak_time_s": summaries["reference"]["wall_peak_time_s"],
                "reference_peak_past_horizon": comparison["chaotic"]
                and summaries["reference"]["wall_peak_time_s"] > horizon}
    stats = {e: ensemble_record[e]["statistic_N"] for e in ENGINES}
    same = ensemble_record.get("same_distribution")
    like = ensemble_record["reference"]["statistic_on_lammps_realisations_N"]
    return {**{f"{e}_wall_peak_N": stats[e] for e in ENGINES}, **common,
            "reference_on_lammps_realisations_N": like,
            "statistic_difference": abs(stats["lammps"] - like) / like,
            "agree_in_distribution": None if same is None else
            min(same["mann_whitney_p"], same["kolmogorov_smirnov_p"]) > P_REJECT,
            # judged on the ensemble, not on one run
            "parted_after_horizon": False, "reference_peak_past_horizon": False}


def past_horizon(row: dict) -> bool:
    """Whether a single run's wall peak, in either engine, comes after its horizon."""
    return row["reference_peak_past_horizon"] or row["parted_after_horizon"]


def engines_apart(row: dict, ensemble_record: dict | None = None) -> str:
    """The ranking's cell on how far apart the engines are, saying what was compared: an
    ensemble's statistics on the same realisations and the two-sample p-values; a single
    run's wall peaks (relative difference) up to the horizon and, for a chaotic scene, over
    the whole run, and whose peak comes after the horizon."""
    if ensemble_record is not None:
        text = f"{row['reference_on_lammps_realisations_N']:.4f} / {row['lammps_wall_peak_N']:.4f}"
        same = ensemble_record.get("same_distribution")
        if same is None:
            return text + "; no two-sample test (fewer than 2 LAMMPS realisations)"
        text += f"; p {same['mann_whitney_p']:.2f} / {same['kolmogorov_smirnov_p']:.2f}"
        return text + ("" if row["agree_in_distribution"] else
                       f": not one distribution (a p-value at most {P_REJECT:g})")
    over = "" if row["agree_to_horizon"] else f" (over {AGREE_REL:.0e})"
    if not row["chaotic"]:  # its horizon is the run's end: one comparison
        return f"{row['whole_run_difference']:.1e}{over}"
    text = (f"{row['relative_difference_within_horizon']:.1e} up to the horizon "
            f"({row['predictability_horizon_s'] * 1e3:.2f} ms){over}, "
            f"{row['whole_run_difference']:.1e} over the whole run")
    if row["reference_peak_past_horizon"]:
        return text + (f": the reference's peak, at {row['wall_peak_time_s'] * 1e3:.2f} ms, is "
                       "past the horizon")
    return text + (": an engine's peak is past the horizon" if row["parted_after_horizon"] else "")


def gather(config: dict, search: dict, results, ensembles_by_scene: dict) -> dict:
    """Per loading, the ranking with both engines' values and the reductions against the
    yardsticks (their value over the candidate's, per engine), and the rows for ranking.csv."""
    rows, loadings = [], {}
    for loading, merged in search["loadings"].items():
        scenes = merged["scenes"]
        values = {name: {**engine_values(results, name, ensembles_by_scene.get(name)),
                         **scenes[name],
                         "timestep_s": scenes[name]["timestep"]["used_timestep_s"],
                         "timestep_verified": scenes[name]["timestep"]["verified"]}
                  for name in scenes}
        yard = {label: values[scene_name(loading, label)] for label in config["yardsticks"]}
        ranked = []
        for row in merged["ranking"]:
            name = scene_name(loading, row["rank"])
            entry = {"loading": loading, "rank": row["rank"], "scene": name,
                     "arrangement": row["arrangement"], "search_wall_peak_N": row["wall_peak_N"],
                     **values[name]}
            for label, y in yard.items():
                for e in ENGINES:
                    entry[f"{e}_reduction_vs_{label}"] = y[f"{e}_wall_peak_N"] / entry[f"{e}_wall_peak_N"]
            ranked.append(entry)
            rows.append(entry)
        loadings[loading] = {"ranking": ranked, "yardsticks": {
            label: {"scene": scene_name(loading, label), **y} for label, y in yard.items()}}
    return {"loadings": loadings, "rows": rows}


def soft_layout(order: str) -> dict:
    """Where an arrangement's soft sections sit: their count and lengths, the first soft bead
    and the stiff beads between the last soft bead and the wall."""
    blocks = design.blocks(order)
    soft = [(sum(n for _, n in blocks[:i]) + 1, n) for i, (m, n) in enumerate(blocks)
            if m == design.SOFT]
    return {"sections": len(soft), "lengths": [n for _, n in soft], "starts": [b for b, _ in soft],
            "first_soft_bead": soft[0][0] if soft else None,
            "stiff_on_the_wall": len(order) - len(order.rstrip(design.STIFF))}


def _span(values) -> str:
    low, high = min(values), max(values)
    return f"{low}" if low == high else f"{low}-{high}"


def paragraph(config: dict, search: dict, gathered: dict) -> list[str]:
    """What the numbers say, one sentence per finding, written from them."""
    out = []
    for loading, entry in gathered["loadings"].items():
        best = entry["ranking"][0]
        merged = search["loadings"][loading]
        stat = f"{merged['ensemble']['statistic']} " if merged["ensemble"] else ""
        layout = soft_layout(merged["ranking"][0]["order"])
        yard = "; ".join(
            f"the {label.replace('_', ' ')}'s is {best['reference_reduction_vs_' + label]:.3g} times "
            f"it (reference; {best['lammps_reduction_vs_' + label]:.3g} in LAMMPS)"
            for label in config["yardsticks"])
        out.append(
            f"Under the {loading} loading the best of {merged['candidates']} arrangements is "
            f"{best['arrangement']}: its {stat}wall peak is {best['reference_wall_peak_N']:.4g} N in "
            f"the reference and {best['lammps_wall_peak_N']:.4g} N in LAMMPS; {yard}. Its "
            + (f"{layout['sections']} soft sections hold {', '.join(map(str, layout['lengths']))} "
               f"beads and start at beads {', '.join(map(str, layout['starts']))}"
               if layout["sections"] > 1 else
               f"soft section holds {layout['lengths'][0]} beads and starts at bead "
               f"{layout['starts'][0]}")
            + f" of {len(merged['ranking'][0]['order'])}.")
        layouts = [soft_layout(r["order"]) for r in merged["ranking"]]
        out.append(
            f"Across the {len(layouts)} best: {_span([x['sections'] for x in layouts])} soft sections "
            f"of {_span([n for x in layouts for n in x['lengths']])} beads each, the first soft bead "
            f"at bead {_span([x['first_soft_bead'] for x in layouts])}, and "
            f"{_span([x['stiff_on_the_wall'] for x in layouts])} stiff bead(s) between the last soft "
            f"bead and the wall" + (
                "; many short soft sections, each pair of interfaces a partial reflector, spread "
                "along the chain, where the paper's containers hold two long ones"
                if min(x["sections"] for x in layouts) > 2 else "") + ".")
        chaotic = [r for r in entry["ranking"] if past_horizon(r)]
        if chaotic:
            several = len(chaotic) > 1
            apart = "; ".join(
                f"rank {r['rank']}: {r['relative_difference_within_horizon']:.1e} up to it, "
                f"{r['whole_run_difference']:.1e} over the whole run" for r in chaotic)
            out.append(
                f"Of the {len(entry['ranking'])} best, rank{'s' if several else ''} "
                f"{', '.join(str(r['rank']) for r in chaotic)} {'are' if several else 'is'} "
                f"chaotic within the window with a wall peak after the predictability horizon, so "
                f"the engines agree on the wall peak only up to the horizon ({apart}): that peak "
                f"is one sample of a chaotic evolution, not a property of the arrangement the "
                f"search can vouch for.")
        out.append(convergence(config, merged, best))
    return out


def main_yardstick(config: dict) -> str:
    """The yardstick the best is set against: double_container, else the first named."""
    return "double_container" if "double_container" in config["yardsticks"] else \
        next(iter(config["yardsticks"]))


def convergence(config: dict, merged: dict, best: dict) -> str:
    """The sentence on whether the search converged, from the merged search and the verified
    best row: the exhaustive best, where the starts ended (their spread, how many on the
    overall best and within NEAR_BEST_REL of it) and the best as a fraction of the first
    yardstick's wall peak in both engines."""
    starts, exhaustive = merged["annealing"], merged["space"]["exhaustive"]
    spread = starts["spread"]
    unit = " N" if merged["objective"] == "wall_peak" else ""
    label = main_yardstick(config)
    fraction = {e: 1.0 / best[f"{e}_reduction_vs_{label}"] for e in ("reference", "lammps")}
    text = (f"The exhaustive search over at most {exhaustive['max_blocks']} blocks "
            f"({exhaustive['candidates']} arrangements) found {exhaustive['best']}; ")
    if spread is None:
        return text + "no start was run."
    return text + (
        f"the {len(starts['starts_best'])} starts ended between {spread['lowest']:.4g} and "
        f"{spread['highest']:.4g}{unit} (at most {spread['largest_excess_rel']:.1%} above the "
        f"best): {starts['same_best']['starts']} on the overall best and "
        f"{starts['near_best']['starts']} within {starts['near_best']['tolerance_rel']:.0%} of "
        f"it. The best, {best['arrangement']}, has {fraction['reference']:.3f} x the "
        f"{label.replace('_', ' ')}'s wall peak in the reference ({fraction['lammps']:.3f} x in "
        f"LAMMPS).")


def figure_scenes(config: dict, search: dict) -> list[tuple[str, str]]:
    """Per loading, (its best scene, its double-container yardstick) for the space-time maps;
    the first yardstick when none is named double_container."""
    label = main_yardstick(config)
    return [(scene_name(loading, 1), scene_name(loading, label)) for loading in search["loadings"]]


def arrays_for_csv(rows: list[dict]) -> list[dict]:
    """The ranking's flat rows (lists dropped)."""
    return [{k: v for k, v in r.items() if not isinstance(v, list | dict | np.ndarray)} for r in rows]
