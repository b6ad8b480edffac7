"""The study of the claim alternating_worse: the alternating chain against the double container.

The paper says a chain of one-by-one alternating steel and PTFE beads protects the wall worse
than the double container. The study reads "one-by-one alternating" in several ways (the
readings of inputs/studies/disagreements.yaml, each replacing the chain of the claim's
alternating scene) and "efficiency" by five measures, under the shock (the claim's loading)
and the solitary striker, each arrangement on its own run and on realisations of the
striker's speed (the double container under shock is chaotic: one run is one sample).
"""

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from analysis import paths
from analysis.measure import metrics, observables
from analysis.measure.runs import Run
from analysis.paper import claims
from analysis.paper.claims import percent
from analysis.plots.style import plt, scene_label
from analysis.setup import scenes
from analysis.setup.scenes import Scene
from analysis.studies.disagreements.common import (
    LOADINGS,
    claims_named,
    finish,
    load_scene,
    reading_chain,
    simulate,
    striker_speed_factors,
)

# Each striker's claim (common.LOADINGS): the shock's, the one examined, then the solitary one's.
CLAIMS = claims_named(*LOADINGS.values())
CLAIM = CLAIMS[0]
LOADING_TITLE = {"shock": "shock", "solitary": "solitary wave"}
DIGITS = {"N": 2, "mN s": 3, "µs": 0, "%": 1}  # a unit's decimals in the report's tables


# ---- the measures of protection -----------------------------------------------------------

@dataclass(frozen=True)
class Efficiency:
    """A measure of how well a chain protects the wall."""

    short: str                        # its name in a sentence
    label: str                        # its name in a table
    unit: str
    scale: float                      # the measure's value times scale is in unit
    measure: Callable[[Run], float]
    worse: int                        # +1: a higher value protects worse; -1: a lower one


def transmitted_energy(beads: int) -> Callable[[Run], float]:
    """The most energy the bottom beads (that many) hold at once
    (analysis.measure.observables.held_energy), over the striker's energy."""
    def measure(run: Run) -> float:
        n = run.model.n_beads
        held = observables.held_energy(run.model, run.trajectory, n - beads + 1, n)
        return float(held.max() / run.model.striker_energy())
    return measure


def efficiencies(bottom_beads: int) -> dict[str, Efficiency]:
    """The measures of protection the study computes: the claim's (the wall peak) and the
    other readings of "efficiency" (the claims' own measures where they have one)."""
    return {
        "wall_peak": Efficiency("wall peak", "wall peak", "N", 1.0, claims.wall_peak, +1),
        "impulse": Efficiency("impulse", "force impulse on the wall", "mN s", 1e3,
                              claims.on_signal("wall_N", metrics.impulse), +1),
        "ramp_time": Efficiency("ramp time", "ramp (rise) time at the wall", "µs", claims.US,
                                claims.on_signal("wall_N", metrics.rise_time), -1),
        "transmitted_energy": Efficiency(
            "transmitted energy", f"most energy in the bottom {bottom_beads} beads at once / "
            "striker's", "%", 100.0, transmitted_energy(bottom_beads), +1),
        "trapped_energy": Efficiency("trapped energy", "late energy in the PTFE / striker's",
                                     "%", 100.0, claims.late_soft_fraction, -1),
    }


# ---- the runs -----------------------------------------------------------------------------

def _spread(values: list[float]) -> dict:
    """Median and range of the finite values (a measure can be NaN: trapped energy while the
    striker still presses), and how many were not finite."""
    finite = [v for v in values if math.isfinite(v)]
    if not finite:
        return {"median": None, "low": None, "high": None, "missing": len(values)}
    return {"median": float(np.median(finite)), "low": min(finite), "high": max(finite),
            "missing": len(values) - len(finite)}


def _arrangement(scene: Scene, factors: list[float], measures: dict[str, Efficiency]) -> dict:
    """Every measure on the scene's own run (nominal) and on each realisation."""
    nominal = simulate(scene)
    realised = [simulate(scenes.with_striker_speed_scaled(scene, f)) for f in factors]
    out = {}
    for name, m in measures.items():
        values = [m.measure(r) for r in realised]
        out[name] = {"nominal": m.measure(nominal), "values": values, **_spread(values)}
    return out


def _compare(alternating: dict, double: dict, measures: dict[str, Efficiency]) -> dict:
    """Per measure: whether the alternating chain protects worse than the double container
    by the medians, and whether every realisation of it does worse than every one of the
    double container (their ranges apart on the worse side)."""
    found = {}
    for name, m in measures.items():
        a, d = alternating[name], double[name]
        if a["median"] is None or d["median"] is None:
            found[name] = {"worse": None, "every_realisation": None}
            continue
        worse = m.worse * (a["median"] - d["median"]) > 0
        apart = (a["low"] > d["high"]) if m.worse > 0 else (a["high"] < d["low"])
        found[name] = {"worse": bool(worse), "every_realisation": bool(worse and apart)}
    return found


def run(config: dict, scenes_dir=paths.SCENES) -> dict:
    """The alternating chain against the double container (the claim alternating_worse under
    shock, and the same chains under the solitary striker): every reading of the chain and the
    double container on their own run and on realisations of the striker's speed, by each
    measure of efficiency; the claim's verdict on the median wall peaks."""
    measures = efficiencies(config["bottom_beads"])
    factors = striker_speed_factors(config["realisations"])
    loadings = {}
    for loading, claim in zip(LOADINGS, CLAIMS, strict=True):
        alt_name, double_name = claim.scenes
        alt, double = load_scene(alt_name, scenes_dir), load_scene(double_name, scenes_dir)
        arrangements = {"double_container": _arrangement(double, factors, measures)}
        for i, reading in enumerate(config["readings"]):
            chain_of = reading_chain(reading, alt, f"alternating.readings[{i}]")
            arrangements[reading["name"]] = _arrangement(replace(alt, chain=chain_of), factors,
                                                         measures)
        compared = {}
        for reading in config["readings"]:
            found = _compare(arrangements[reading["name"]], arrangements["double_container"],
                             measures)
            # the claim's own rule on the median wall peaks (its loading is the shock)
            found["wall_peak"]["claim_verdict"] = CLAIM.verdict(
                (arrangements[reading["name"]]["wall_peak"]["median"],
                 arrangements["double_container"]["wall_peak"]["median"]))
            compared[reading["name"]] = found
        loadings[loading] = {"scenes": [alt_name, double_name],
                             "striker_mass_kg": alt.striker.mass,
                             "arrangements": arrangements, "compared": compared}
    double = load_scene(CLAIM.scenes[1], scenes_dir)
    result = {
        "claim": CLAIM.key, "statement": CLAIM.statement,
        "readings": [{"name": "double_container",
                      "label": "the claim's double container, sections of "
                               f"{'-'.join(str(s.count) for s in double.chain)} beads from the top"}]
                    + [{"name": r["name"], "label": r["label"]} for r in config["readings"]],
        "measures": {n: {"short": m.short, "label": m.label, "unit": m.unit, "scale": m.scale,
                         "worse_when": "higher" if m.worse > 0 else "lower"}
                     for n, m in measures.items()},
        "realisations": {**config["realisations"], "striker_speed_factors": factors},
        "loadings": loadings,
        "runs": len(LOADINGS) * (1 + len(config["readings"])) * (1 + len(factors)),
    }
    result["conclusion"] = conclusion(result)
    return result


# ---- the conclusion -----------------------------------------------------------------------

def named(name: str) -> str:
    """A reading as the report's words and tables name it ('soft section'); the report
    defines each name by the reading's label (table: readings)."""
    return f"'{scene_label(name)}'"


def _names(names: list[str], total: int) -> str:
    """Reading names as a sentence lists them ("all 4" when that is all of them)."""
    if not names:
        return "none"
    if len(names) == total and total > 1:
        return f"all {total} readings"
    quoted = [named(n) for n in names]
    return quoted[0] if len(quoted) == 1 else ", ".join(quoted[:-1]) + " and " + quoted[-1]


def conclusion(result: dict) -> str:
    """Under shock (the claim's loading): the readings in which the alternating chain's median
    wall peak is above the double container's (the paper's statement; and those in which every
    realisation is) and below it; by which other measures it protects worse in every
    realisation, in which readings; under the solitary striker, by the wall peak; and so where
    the paper's statement holds."""
    readings = [r["name"] for r in result["readings"][1:]]
    total = len(readings)
    spec = result["realisations"]
    measures = result["measures"]

    def worse(loading: str, measure: str, every: bool = False) -> list[str]:
        compared = result["loadings"][loading]["compared"]
        return [r for r in readings
                if compared[r][measure]["every_realisation" if every else "worse"]]

    shock = result["loadings"]["shock"]["arrangements"]
    double = shock["double_container"]["wall_peak"]["median"]
    higher = worse("shock", "wall_peak")
    lower = [r for r in readings if r not in higher]

    def peaks(names):
        return ", ".join(f"{shock[r]['wall_peak']['median']:.1f}" for r in names) + " N"

    text = (f"Under shock ({spec['count']} realisations, striker speeds within "
            f"±{percent(spec['striker_speed_spread'])}) the alternating chain's median wall peak is "
            f"above the double container's {double:.1f} N, as the paper says, ")
    if higher:
        text += (f"in {_names(higher, total)} ({peaks(higher)}; in every realisation in "
                 f"{_names(worse('shock', 'wall_peak', True), total)})")
    else:
        text += "in no reading"
    if lower:
        text += f" and below it in {_names(lower, total)} ({peaks(lower)})"
    robust = {m: worse("shock", m, True) for m in measures if m != "wall_peak"}
    found = [f"by the {measures[m]['short']} in {_names(names, total)}"
             for m, names in robust.items() if names]
    text += ("; in every realisation it protects worse " + ", ".join(found) if found else
             "; by no other measure does it protect worse in every realisation")
    text += (f"; under the solitary striker its wall peak is higher in "
             f"{_names(worse('solitary', 'wall_peak', True), total)}")
    everywhere = [measures[m]["short"] for m, names in robust.items() if len(names) == total]
    always = worse("shock", "wall_peak", True)
    by_median = [r for r in higher if r not in always]
    held = ([f"in every realisation in {_names(always, total)}"] if always else []) + \
        ([f"by the median only in {_names(by_median, total)}"] if by_median else [])
    reconciling = (f"the paper's statement holds for the shock wall peak {' and '.join(held)}"
                   if higher else "no reading reconciles the shock wall peak with the paper")
    if everywhere:
        reconciling += (f", and for the {' and the '.join(everywhere)} in every reading of "
                        "the chain")
    return f"{text}: {reconciling}."


# ---- the figure and the report's table ----------------------------------------------------

def figure(result: dict, base):
    """Each measure of protection (columns) under each striker (rows): every arrangement's
    realisations (dots), their median (bar) and the scenes' own run (cross), the double
    container's range shaded across the panel."""
    loadings, measures = result["loadings"], result["measures"]
    names = [r["name"] for r in result["readings"]]
    fig, axes = plt.subplots(len(loadings), len(measures), squeeze=False,
                             figsize=(2.3 * len(measures) + 1.6, 1.0 + 0.45 * len(names)
                                      * len(loadings)), sharey=True)
    y = np.arange(len(names))
    for row, (loading, found) in zip(axes, loadings.items(), strict=True):
        for ax, (key, m) in zip(row, measures.items(), strict=True):
            arrangements = found["arrangements"]
            double = arrangements["double_container"][key]
            if double["median"] is not None:
                ax.axvspan(double["low"] * m["scale"], double["high"] * m["scale"],
                           color="0.9", zorder=0)
            for i, name in enumerate(names):
                a = arrangements[name][key]
                values = np.array(a["values"], dtype=float) * m["scale"]
                jitter = (np.arange(values.size) / max(values.size - 1, 1) - 0.5) * 0.36
                ax.plot(values, i + jitter, ".", color="C0" if i else "k", ms=3, alpha=0.6)
                if a["median"] is not None:
                    ax.plot([a["median"] * m["scale"]] * 2, [i - 0.3, i + 0.3],
                            color="C3", lw=1.6)
                ax.plot(a["nominal"] * m["scale"], i, "x", color="k", ms=5)
            arrow = "worse →" if m["worse_when"] == "higher" else "← worse"
            ax.set_title(f"{m['short']} ({m['unit']})\n{arrow}", fontsize=8)
            ax.tick_params(labelsize=7)
            ax.grid(axis="x", color="0.93", lw=0.6)
        row[0].set_ylabel(f"{LOADING_TITLE[loading]}: "
                          f"{found['striker_mass_kg'] * 1e3:g} g striker")
    axes[0, 0].set_yticks(y, [scene_label(n) for n in names], fontsize=7)
    axes[0, 0].set_ylim(len(names) - 0.5, -0.5)
    count = result["realisations"]["count"]
    spread = result["realisations"]["striker_speed_spread"]
    fig.text(0.01, -0.01, f"dots: {count} realisations (striker speed within "
             f"±{spread * 100:g} %); "
             "red bar: their median; x: the scene's own striker speed; grey band: the double "
             "container's range", fontsize=7, ha="left", va="top")
    return finish(fig, "Alternating chain against the double container: every reading, every "
                  "measure", base)


def _range(entry: dict, scale: float, digits: int) -> str:
    """A measure's median [low-high] over the realisations, and the scene's own run."""
    if entry["median"] is None:
        return "n/a"
    f = f".{digits}f"
    text = (f"{entry['median'] * scale:{f}} [{entry['low'] * scale:{f}}-"
            f"{entry['high'] * scale:{f}}] ({entry['nominal'] * scale:{f}})")
    return text + (f", {entry['missing']} n/a" if entry["missing"] else "")


def _mark(found: dict | None) -> str:
    """Whether the alternating chain protects worse than the double container by a measure."""
    if found is None:
        return ""
    if found["worse"] is None:
        return " n/a"
    if found["every_realisation"]:
        return " **worse in every realisation**"
    return " worse (median)" if found["worse"] else " better (median)"


def table(result: dict) -> dict:
    """The report's tables: the readings, each name as the tables and the conclusion use it
    beside the label that defines it; per striker, each arrangement's range by each measure,
    marked by how it compares with the double container; the measures and the realisations."""
    measures = result["measures"]
    tables = []
    for loading, found in result["loadings"].items():
        rows = []
        for reading in result["readings"]:
            name = reading["name"]
            compared = found["compared"].get(name)
            rows.append({"arrangement": named(name), "cells": [
                _range(found["arrangements"][name][m], measures[m]["scale"],
                       DIGITS.get(measures[m]["unit"], 3))
                + _mark(compared[m] if compared else None) for m in measures]})
        tables.append({"loading": loading, "scenes": found["scenes"],
                       "striker_g": found["striker_mass_kg"] * 1e3, "rows": rows})
    return {"readings": [{"name": named(r["name"]), "label": r["label"]} for r in result["readings"]],
            "tables": tables,
            "measures": [{"label": m["label"], "unit": m["unit"],
                          "worse_when": m["worse_when"]} for m in measures.values()],
            "realisations": result["realisations"]}
