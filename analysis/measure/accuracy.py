"""Accuracy of a run against a converged answer of the same scene, and what it predicts.

A run and the converged answer (analysis.engines.adaptive at a tight tolerance) of the
same scene are compared on the sample times they share (the study's grid):

- wall-peak error: the step wall peak (observables.step_wall_peak) relative to the
  converged one, and its time error; the sampled wall peak likewise;
- signals error: ||x - x*|| / ||x*|| over the wall and sensor forces together, each minus
  its value at t = 0 (the dynamic force);
- energy error: the largest |E(t) - E(0)| over the run, relative to the striker's energy.

A timestep sweep gives each method's observed order (the slope of log error against
log dt where the error is above round-off and below 1 %), and the error model
error ~ C (dt / t_c)^p with t_c the chain's shortest Hertz time
(ChainModel.shortest_time_scale), from which a timestep is chosen for a tolerance.
"""

import math

import numpy as np
import pandas as pd

from analysis.engines.trajectory import Trajectory
from analysis.measure import metrics, observables
from analysis.model.chain import ChainModel

BROKEN = 1.0  # a run whose wall-peak or energy error reaches 100 % has broken down
# The range of an error in which its slope can be the method's order: above 1e-10 (the
# converged wall peaks agree with Richardson-extrapolated Verlet to 1e-9 or better, see
# converged.json; a sweep's own floor is cut by `asymptotic`) and below 1 %, where the error
# stops following a power law.
ORDER_RANGE = (1e-10, 1e-2)


def ladder(smallest: float, largest: float) -> list[float]:
    """The 1-2-5 sequence of times from smallest to largest (inclusive, to 1e-9 relative)."""
    out, decade = [], 10.0 ** math.floor(math.log10(smallest) + 1e-9)
    while decade <= largest * (1 + 1e-9):
        for m in (1.0, 2.0, 5.0):
            t = float(f"{m * decade:.3g}")
            if smallest * (1 - 1e-9) <= t <= largest * (1 + 1e-9):
                out.append(t)
        decade *= 10.0
    return out


def on_grid(table: pd.DataFrame, grid: float) -> pd.DataFrame:
    """The rows of a signals table at whole multiples of grid, indexed by that multiple."""
    index = table["time_s"].to_numpy() / grid
    whole = np.abs(index - np.round(index)) < 1e-6
    rows = table[whole]
    return rows.set_index(np.round(index[whole]).astype(int))


def _dynamic_forces(model: ChainModel, table: pd.DataFrame) -> np.ndarray:
    columns = ["wall_N"] + [f"{name}_N" for name in model.scene.sensors]
    forces = table[columns].to_numpy()
    return forces - forces[0]


def signals_error(model: ChainModel, table: pd.DataFrame, converged: pd.DataFrame,
                  grid: float) -> float:
    """Relative L2 of the wall and sensor forces on the sample times both tables share."""
    run, exact = on_grid(table, grid), on_grid(converged, grid)
    shared = run.index.intersection(exact.index)
    a = _dynamic_forces(model, run.loc[shared])
    b = _dynamic_forces(model, exact.loc[shared])
    return metrics.norm(a - b) / metrics.norm(b)


def energy_error(model: ChainModel, table: pd.DataFrame) -> float:
    """Largest |E_total(t) - E_total(0)| over the striker's energy."""
    total = table["energy_total_J"].to_numpy()
    return float(np.abs(total - total[0]).max() / model.striker_energy())


def run_errors(model: ChainModel, traj: Trajectory, table: pd.DataFrame,
               converged_traj: Trajectory, converged_table: pd.DataFrame, grid: float) -> dict:
    """The errors of one run against the converged answer (NaN where the run is not finite)."""
    peak, when = observables.step_wall_peak(traj)
    exact, exact_when = observables.step_wall_peak(converged_traj)
    sampled, _ = observables.wall_peak(table)
    scale = exact if exact > 0 else math.nan  # no wall (or no pulse on it): no wall-peak error
    with np.errstate(invalid="ignore", over="ignore"):
        out = {"wall_peak_N": peak, "wall_peak_rel_error": abs(peak - exact) / scale,
               "wall_peak_time_error_s": when - exact_when,
               "sampled_wall_peak_N": sampled,
               "sampled_wall_peak_rel_error": abs(sampled - exact) / scale,
               "signals_rel_l2": signals_error(model, table, converged_table, grid),
               "energy_rel_error": energy_error(model, table)}
    return {k: (v if math.isfinite(v) else math.nan) for k, v in out.items()}


def broken(errors: dict) -> bool:
    """Whether a run has broken down: non-finite, or a wall-peak or energy error of 100 %."""
    values = (errors["wall_peak_rel_error"], errors["energy_rel_error"])
    return any(not math.isfinite(v) or v >= BROKEN for v in values)


def asymptotic(timesteps, errors) -> np.ndarray:
    """Which points of one sweep follow the method's power law: within ORDER_RANGE, and from
    the timestep of the smallest error up (below it the error no longer falls with the
    timestep: round-off of the positions, which grows with the number of steps, or the
    converged answer's own error)."""
    dt, err = np.asarray(timesteps, float), np.asarray(errors, float)
    finite = np.isfinite(err) & (err > 0)
    if not finite.any():
        return finite
    from_floor = dt >= dt[finite][np.argmin(err[finite])]
    return finite & from_floor & (err > ORDER_RANGE[0]) & (err < ORDER_RANGE[1])


def observed_order(timesteps, errors) -> float:
    """Least-squares slope of log error against log timestep over the asymptotic points
    (asymptotic); NaN if fewer than three."""
    dt, err = np.asarray(timesteps, float), np.asarray(errors, float)
    keep = asymptotic(dt, err)
    if keep.sum() < 3:
        return math.nan
    return float(np.polyfit(np.log(dt[keep]), np.log(err[keep]), 1)[0])


def richardson(coarse: float, fine: float, ratio: float = 2.0, order: float = 2.0) -> float:
    """The Richardson extrapolation of a quantity computed at h and h / ratio by a method of
    the given order."""
    return fine + (fine - coarse) / (ratio ** order - 1.0)


def fit_error_model(sweep: pd.DataFrame) -> dict:
    """error ~ C (dt / t_c)^p per integrator, from timestep-sweep rows (columns scene, engine,
    integrator, timestep_s, time_scale_s, wall_peak_rel_error, chaotic): p is the median
    observed order over the scenes and engines, C the largest error / (dt / t_c)^p over the
    asymptotic range, so the model errs on the safe side for every scene of the study.

    Chaotic scenes are left out: there the error of a timestep is amplified by the chain's
    sensitivity, by orders of magnitude that t_c does not predict (--timestep auto verifies
    its choice by a run at half the timestep instead)."""
    model = {}
    for integrator, rows in sweep[~sweep["chaotic"].astype(bool)].groupby("integrator"):
        orders = [observed_order(g["timestep_s"], g["wall_peak_rel_error"])
                  for _, g in rows.groupby(["scene", "engine"])]
        orders = [p for p in orders if math.isfinite(p)]
        if not orders:
            continue
        p = float(np.median(orders))
        ratios = []
        for _, g in rows.groupby(["scene", "engine"]):
            keep = asymptotic(g["timestep_s"], g["wall_peak_rel_error"])
            x = (g["timestep_s"] / g["time_scale_s"])[keep]
            ratios += list(g["wall_peak_rel_error"][keep] / x ** p)
        model[integrator] = {"order": p, "constant": float(max(ratios)),
                             "observed_orders": orders, "points": len(ratios)}
    return model


def predicted_error(fit: dict, timestep: float, time_scale: float) -> float:
    """The wall-peak relative error the error model predicts at this timestep."""
    return fit["constant"] * (timestep / time_scale) ** fit["order"]


def timestep_for(fit: dict, tolerance: float, time_scale: float) -> float:
    """The largest timestep whose predicted wall-peak error is the tolerance."""
    return time_scale * (tolerance / fit["constant"]) ** (1.0 / fit["order"])


def reliable_runs(rows: pd.DataFrame, target: float, column: str = "wall_peak_rel_error"
                  ) -> pd.DataFrame:
    """The runs of one method's sweep that meet the target together with every more accurate
    run of the sweep (smaller timesteps, or tighter tolerances): a run that meets it by the
    luck of an error changing sign, past a run that misses it, does not count."""
    if rows.empty:
        return rows
    adaptive = rows["sweep"].iloc[0] == "tolerance"
    ordered = rows.sort_values("tolerance" if adaptive else "timestep_s")
    meets = (ordered["status"] == "ok") & (ordered[column] <= target)
    return ordered[meets.cummin()]


def cheapest(table: pd.DataFrame, scene: str, target: float,
             column: str = "wall_peak_rel_error") -> list[dict]:
    """Per method, its cheapest reliable run for the target on the scene (fastest first)."""
    rows = table[(table["scene"] == scene) & table["sweep"].isin(["timestep", "tolerance"])]
    best = []
    for _, group in rows.groupby(["engine", "integrator"], sort=False):
        ok = reliable_runs(group, target, column)
        if len(ok):
            best.append(ok.loc[ok["wall_clock_s"].idxmin()].to_dict())
    return sorted(best, key=lambda r: r["wall_clock_s"])
