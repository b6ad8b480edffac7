"""LAMMPS against the reference integrator, for one scene at the same timestep."""

import json
from pathlib import Path

import numpy as np
import pandas as pd

from analysis import metrics, observables
from analysis.files import write_json

PEAK_TOLERANCE = 0.005  # the wall peaks of the two codes must differ by less than 0.5 %


def relative_l2(a: np.ndarray, b: np.ndarray) -> float:
    """||a - b|| / ||b|| on the dynamic parts (static load removed), so that the static
    offset does not dilute the difference."""
    da, db = metrics.dynamic(a), metrics.dynamic(b)
    norm = np.linalg.norm(db)
    return float(np.linalg.norm(da - db) / norm) if norm > 0 else float(np.linalg.norm(da))


def compare(lammps: pd.DataFrame, reference: pd.DataFrame, lammps_summary: dict,
            reference_summary: dict) -> dict:
    if not np.array_equal(lammps["time_s"].to_numpy(), reference["time_s"].to_numpy()):
        raise ValueError("the two runs were not sampled at the same times")
    peak_l, peak_r = observables.wall_peak(lammps)[0], observables.wall_peak(reference)[0]
    force_columns = [c for c in reference.columns if c.endswith("_N")]
    peak_difference = abs(peak_l - peak_r) / abs(peak_r)
    return {
        "scene": reference_summary["scene"],
        "wall_peak_N": {"lammps": peak_l, "reference": peak_r},
        "wall_peak_relative_difference": peak_difference,
        "wall_peak_agrees": bool(peak_difference < PEAK_TOLERANCE),
        "relative_l2": {c: relative_l2(lammps[c].to_numpy(), reference[c].to_numpy())
                        for c in force_columns},
        "energy_total_max_difference_J": float(
            np.abs(lammps["energy_total_J"] - reference["energy_total_J"]).max()),
        "wall_clock_s": {"lammps": lammps_summary["wall_clock_s"],
                         "reference": reference_summary["wall_clock_s"]},
        "steps": reference_summary["steps"], "timestep_s": reference_summary["timestep_s"],
    }


def _read(folder: Path):
    return (pd.read_csv(folder / "signals.csv"),
            json.loads((folder / "summary.json").read_text()))


def compare_files(lammps_dir, reference_dir, out) -> dict:
    """Compare two engine output folders (signals.csv, summary.json); write out as JSON."""
    (sig_l, sum_l), (sig_r, sum_r) = _read(Path(lammps_dir)), _read(Path(reference_dir))
    result = compare(sig_l, sig_r, sum_l, sum_r)
    write_json(out, result)
    return result
