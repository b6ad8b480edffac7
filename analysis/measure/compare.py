"""LAMMPS against the reference integrator, for one scene at the same timestep.

Some scenes are chaotic: under the 63 g striker the beads rattle, and a perturbation of
PERTURBATION in the striker's speed changes the late wall force by tens of percent.
Round-off differences between two correct codes grow the same way. So the comparison has a
*predictability horizon*: the last sample at which a reference run with the striker's speed
scaled by 1 + PERTURBATION still agrees with the unperturbed one to within DEPARTURE of
every force signal's peak. Up to it, both codes must agree closely; after it, each code
gives one equally valid sample of a chaotic evolution and only statistics can be compared.
"""

import numpy as np
import pandas as pd

from analysis.measure import metrics, observables

PERTURBATION = 1e-12    # relative change of the striker's speed in the perturbed reference run
DEPARTURE = 1e-3        # a departure of 0.1 % of a signal's peak ends the horizon
PEAK_TOLERANCE = 0.005  # the wall peaks of the two codes must differ by less than 0.5 %


def relative_l2(a: np.ndarray, b: np.ndarray) -> float:
    """||a - b|| / ||b|| on the dynamic parts (static load removed), so that the static
    offset does not dilute the difference."""
    da, db = metrics.dynamic(a), metrics.dynamic(b)
    norm = metrics.norm(db)
    return metrics.norm(da - db) / norm if norm > 0 else metrics.norm(da)


def force_columns(table: pd.DataFrame) -> list[str]:
    return [c for c in table.columns if c.endswith("_N")]


def predictability_horizon(reference: pd.DataFrame, perturbed: pd.DataFrame) -> float:
    """The time (s) of the last sample before the perturbed reference first departs from the
    reference by more than DEPARTURE of a force signal's peak (t = 0 if it departs at once);
    the run's end if it never departs."""
    t = reference["time_s"].to_numpy()
    first = t.size
    for column in force_columns(reference):
        a = metrics.dynamic(reference[column].to_numpy())
        b = metrics.dynamic(perturbed[column].to_numpy())
        scale = np.abs(a).max()
        departed = np.flatnonzero(np.abs(a - b) > DEPARTURE * scale) if scale > 0 else []
        if len(departed):
            first = min(first, int(departed[0]))
    return float(t[max(first - 1, 0)]) if first < t.size else float(t[-1])


def predictability(reference: pd.DataFrame, perturbed: pd.DataFrame) -> tuple[float, bool]:
    """The predictability horizon (s, predictability_horizon) and whether the scene is
    chaotic: whether the horizon comes before the run's end. The reference and its perturbed
    twin decide it, not LAMMPS, so it is known once the reference has run."""
    found = predictability_horizon(reference, perturbed)
    return found, found < float(reference["time_s"].iloc[-1])


def wall_peak_until(table: pd.DataFrame, until: float) -> float:
    """The sampled wall peak (N, observables.wall_peak) of a signals table up to a time (s):
    a chaotic scene's is compared up to its predictability horizon."""
    return observables.wall_peak(table[table["time_s"] <= until])[0]


def relative_difference(a: float, b: float) -> float:
    """|a - b| / |b|; 0 when both are 0 (a pulse that never reaches the wall gives both
    wall peaks 0), infinite when only b is."""
    if b == 0:
        return 0.0 if a == 0 else float("inf")
    return abs(a - b) / abs(b)


def compare(lammps: pd.DataFrame, reference: pd.DataFrame, perturbed: pd.DataFrame,
            lammps_summary: dict, reference_summary: dict) -> dict:
    """The comparison record of one scene (comparison.json): wall peaks over the whole run
    and up to the horizon, their relative differences, relative L2 of every force signal,
    the largest difference of the total energy, and both engines' wall-clock times."""
    if not np.array_equal(lammps["time_s"].to_numpy(), reference["time_s"].to_numpy()):
        raise ValueError("the two runs were not sampled at the same times")
    end = float(reference["time_s"].iloc[-1])
    horizon, chaotic = predictability(reference, perturbed)
    peaks = {"lammps": wall_peak_until(lammps, end), "reference": wall_peak_until(reference, end)}
    within = {"lammps": wall_peak_until(lammps, horizon), "reference": wall_peak_until(reference, horizon)}
    difference = relative_difference(peaks["lammps"], peaks["reference"])
    difference_within = relative_difference(within["lammps"], within["reference"])
    early = reference["time_s"] <= horizon
    return {
        "scene": reference_summary["scene"],
        "wall_peak_N": peaks,
        "wall_peak_relative_difference": difference,
        "predictability_horizon_s": horizon,
        "chaotic": chaotic,
        "wall_peak_within_horizon_N": within,
        "wall_peak_within_horizon_relative_difference": difference_within,
        "wall_peak_agrees": bool(difference_within < PEAK_TOLERANCE),
        "relative_l2": {c: relative_l2(lammps[c].to_numpy(), reference[c].to_numpy())
                        for c in force_columns(reference)},
        "relative_l2_within_horizon": {
            c: relative_l2(lammps[c][early].to_numpy(), reference[c][early].to_numpy())
            for c in force_columns(reference)},
        "energy_total_max_difference_J": float(
            np.abs(lammps["energy_total_J"] - reference["energy_total_J"]).max()),
        "wall_clock_s": {"lammps": lammps_summary["wall_clock_s"],
                         "reference": reference_summary["wall_clock_s"]},
        "steps": reference_summary["steps"], "timestep_s": reference_summary["timestep_s"],
    }


def agreement(comparison: dict) -> dict:
    """The comparison's verdict on the wall peak, and what it covers: the whole run, or for
    a chaotic scene the run up to its predictability horizon (after it each code gives one
    sample of a chaotic evolution, and only an ensemble of runs can be compared)."""
    horizon = comparison["predictability_horizon_s"]
    return {"wall_peak_agrees": comparison["wall_peak_agrees"],
            "over": (f"to the predictability horizon ({horizon * 1e3:.4g} ms)"
                     if comparison["chaotic"] else "the whole run"),
            "chaotic": comparison["chaotic"], "predictability_horizon_s": horizon,
            # the verdict's own number: the sampled wall peaks up to the horizon
            "wall_peak_relative_difference":
                comparison["wall_peak_within_horizon_relative_difference"],
            "tolerance": PEAK_TOLERANCE}


def describe_both(summary: dict) -> list[str]:
    """A few lines for a person of a scene's record in both engines (runner.both_summary)."""
    agreed, peaks, times = summary["agreement"], summary["wall_peak_N"], summary["wall_peak_time_s"]
    timestep = summary["timestep"]
    if "estimated_wall_peak_rel_error" in timestep:
        estimate = (f"~{timestep['estimated_wall_peak_rel_error']:.2g}, estimated by runs at "
                    f"half of it (--timestep auto: {'' if timestep['verified'] else 'NOT '}"
                    f"within the tolerance {timestep['tolerance']:g})")
    elif timestep["predicted_wall_peak_rel_error"] is None:
        estimate = "not predicted (no wall peak)"
    else:
        estimate = (f"~{timestep['predicted_wall_peak_rel_error']:.2g}, predicted by the "
                    "accuracy study's error model")
    verdict = "agree" if agreed["wall_peak_agrees"] else "DISAGREE"
    warnings = sorted({w for found in summary["warnings"].values() for w in found})
    return [f"{summary['scene']}: the engines {verdict} on the wall peak (relative difference "
            f"{agreed['wall_peak_relative_difference']:.2g}, tolerance {agreed['tolerance']:g}; "
            f"{agreed['over']})",
            "wall peak over every step: " + ", ".join(
                f"{name} {peaks[e]:.6g} N at {times[e] * 1e3:.4g} ms"
                for e, name in (("reference", "reference"), ("lammps", "LAMMPS"))),
            f"timestep {summary['timestep_s']:g} s ({summary['steps']} steps): the wall peak's "
            f"error from it {estimate}",
            *([f"warning: {w}" for w in warnings] or ["warnings: none"])]
