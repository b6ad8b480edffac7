"""The accuracy section of the report: the converged answers and how they are known to be
converged, the observed orders, where each method breaks down, the cheapest way to each
target, and what the output interval does; from the study's files (results/accuracy/)."""

import json
import math
from pathlib import Path

import pandas as pd

from analysis import paths, runner
from analysis.captions import caption
from analysis.measure import accuracy
from analysis.measure.auto_timestep import error_model
from analysis.studies.accuracy import FIGURES
from analysis.studies.accuracy.figures import METHOD_STYLE, QUANTITIES


def _method(engine: str, integrator: str) -> str:
    return METHOD_STYLE[(engine, integrator)]["label"]


def _setting(row) -> str:
    if row["integrator"] == "adaptive":
        return f"rtol {row['tolerance']:g}"
    return f"dt {row['timestep_s']:g} s"


def _orders(table: pd.DataFrame) -> list[dict]:
    sweep = table[(table["sweep"] == "timestep") & (table["status"] == "ok")]
    rows = []
    for (engine, integrator), group in sweep.groupby(["engine", "integrator"], sort=False):
        cells = {}
        for column, _ in QUANTITIES:
            found = []
            for _, g in group.groupby("scene", sort=False):
                p = accuracy.observed_order(g["timestep_s"], g[column])
                found.append(f"{p:.2f}" if math.isfinite(p) else "n/a")
            cells[column] = " / ".join(found)
        rows.append({"method": _method(engine, integrator), **cells})
    return rows


def _order_range(table: pd.DataFrame, integrator: str, columns) -> str:
    """The observed orders of one integrator on these quantities, over the predictable
    scenes, as 'lo to hi'."""
    sweep = table[(table["sweep"] == "timestep") & (table["status"] == "ok")
                  & (table["integrator"] == integrator) & ~table["chaotic"].astype(bool)]
    found = [accuracy.observed_order(g["timestep_s"], g[c])
             for _, g in sweep.groupby(["scene", "engine"]) for c in columns]
    found = [p for p in found if math.isfinite(p)]
    return f"{min(found):.1f} to {max(found):.1f}" if found else "not measurable"


def _breakdown(table: pd.DataFrame) -> list[dict]:
    sweep = table[table["sweep"] == "timestep"]
    rows = []
    for (scene, engine, integrator), g in sweep.groupby(["scene", "engine", "integrator"],
                                                       sort=False):
        ok, bad = g[g["status"] == "ok"], g[g["status"] != "ok"]
        rows.append({"scene": scene, "method": _method(engine, integrator),
                     "largest": f"{ok['timestep_s'].max():g}" if len(ok) else "none",
                     "error_there": (f"{ok['wall_peak_rel_error'].iloc[-1]:.2g}" if len(ok)
                                     else ""),
                     "broken": f"{bad['timestep_s'].min():g}" if len(bad) else "not reached"})
    return rows


def _floor(converged: dict, column: str) -> float:
    """What the converged answer can vouch for: the larger of its two checks' agreements."""
    key = "wall_peak" if column == "wall_peak_rel_error" else "signals_rel_l2"
    return max(converged["self_agreement"][key], converged["richardson_verlet"][key])


def _cheapest(table: pd.DataFrame, targets, converged: dict) -> list[dict]:
    rows = []
    for scene in dict.fromkeys(table["scene"]):
        for target in targets:
            for column, what in (("wall_peak_rel_error", "wall peak"),
                                 ("signals_rel_l2", "signals")):
                floor = _floor(converged[scene], column)
                if target < floor:
                    rows.append({"scene": scene, "target": f"{target:g}", "what": what,
                                 "cheapest": f"not measurable: the converged answer is good to "
                                             f"{floor:.1g} here", "others": ""})
                    continue
                best = accuracy.cheapest(table, scene, target, column)
                cells = [f"{_method(r['engine'], r['integrator'])}, {_setting(r)}: "
                         f"{r['wall_clock_s'] * 1e3:.3g} ms" for r in best]
                rows.append({"scene": scene, "target": f"{target:g}", "what": what,
                             "cheapest": cells[0] if cells else "none reaches it",
                             "others": "; ".join(cells[1:])})
    return rows


def _output_interval(table: pd.DataFrame) -> list[dict]:
    rows = []
    for scene, g in table[table["sweep"] == "output_interval"].groupby("scene", sort=False):
        rows.append({"scene": scene, "step": f"{g['wall_peak_rel_error'].iloc[0]:.2g}",
                     "sampled": ", ".join(f"{iv * 1e6:g} µs: {e:.2g}" for iv, e in
                                          zip(g["output_interval_s"],
                                              g["sampled_wall_peak_rel_error"], strict=True))})
    return rows


def _recommended(table: pd.DataFrame, fits: dict, targets) -> list[dict]:
    if "verlet" not in fits:
        return []
    rows = []
    for scene, g in table.groupby("scene", sort=False):
        t_c = g["time_scale_s"].iloc[0]
        cells = {f"{t:g}": f"{accuracy.timestep_for(fits['verlet'], t, t_c):.2g} s"
                 for t in targets}
        rows.append({"scene": scene, "time_scale": f"{t_c:.3g}", "chaotic": bool(
            g["chaotic"].iloc[0]), "timesteps": cells})
    return rows


def _answers(table: pd.DataFrame, targets, converged: dict) -> list[str]:
    """The section's answers in sentences, from the data: the cheapest method per target on
    the predictable scenes, where each method breaks down, and what the output interval does."""
    predictable = [s for s in dict.fromkeys(table["scene"]) if not
                   table[table["scene"] == s]["chaotic"].astype(bool).iloc[0]]
    answers = []
    for target in targets:
        for column, what in (("wall_peak_rel_error", "wall peak"), ("signals_rel_l2", "signals")):
            winners = []
            for scene in predictable:
                if target < _floor(converged[scene], column):
                    continue
                best = accuracy.cheapest(table, scene, target, column)
                if best:
                    winners.append(f"{_method(best[0]['engine'], best[0]['integrator'])} "
                                   f"({_setting(best[0])}, {best[0]['wall_clock_s'] * 1e3:.2g} ms)"
                                   f" on {scene}")
            if winners:
                answers.append(f"{what.capitalize()} to {target:g}: cheapest is "
                               + "; ".join(winners) + ".")
            else:
                answers.append(f"{what.capitalize()} to {target:g}: not measurable or not reached "
                               "on the predictable scenes (below the converged answer's floor).")
    same = table[(table["sweep"] == "timestep") & (table["status"] == "ok")]
    ref = same[(same["engine"] == "reference") & (same["integrator"] == "verlet")]
    lmp = same[(same["engine"] == "lammps")]
    both = ref.merge(lmp, on=["scene", "timestep_s"], suffixes=("_r", "_l"))
    if len(both):
        ratio = (both["wall_clock_s_l"] / both["wall_clock_s_r"]).median()
        agree = (both["wall_peak_N_l"] / both["wall_peak_N_r"] - 1).abs().max()
        answers.append(f"At the same timestep LAMMPS and the reference make the same error (wall "
                       f"peaks within {agree:.1g} of each other) and LAMMPS takes a median "
                       f"{ratio:.0f}x longer (its loop time with dumps every grid interval).")
    sweep = table[table["sweep"] == "timestep"]
    for (engine, integrator), g in sweep.groupby(["engine", "integrator"], sort=False):
        bad = g[g["status"] != "ok"]
        if len(bad):
            lo, hi = bad["timestep_s"].min(), bad["timestep_s"].max()
            where = f"at {lo:g} s" if lo == hi else f"at {lo:g} to {hi:g} s"
            answers.append(f"{_method(engine, integrator)} breaks down {where} (its first "
                           "broken timestep on each scene).")
    rows = table[(table["sweep"] == "output_interval") & table["scene"].isin(predictable)]
    if len(rows):
        step = rows.groupby("scene")["wall_peak_rel_error"].first()
        worst = rows.groupby("output_interval_s")["sampled_wall_peak_rel_error"].max()
        answers.append("The output interval does not change the wall peak over every step "
                       f"(error {step.max():.1g} at most here); the peak over the samples is "
                       "off by up to " + ", ".join(f"{e:.1g} at {iv * 1e6:g} µs" for iv, e in
                                                    worst.items()) + ".")
    return [a[0].upper() + a[1:] for a in answers]


def context(root, out: Path) -> dict | None:
    """The section's template context; None when the study has not run."""
    table_path = paths.accuracy_file(root, "accuracy.csv")
    if not table_path.exists():
        return None
    table = pd.read_csv(table_path)
    config = json.loads(paths.accuracy_file(root, "study.json").read_text())
    targets = config["targets"]
    timestep_targets = sorted({*targets, runner.TOLERANCE}, reverse=True)  # and simulate's default
    converged = json.loads(paths.accuracy_file(root, "converged.json").read_text())
    fresh = json.loads(paths.accuracy_file(root, "error_model.json").read_text())
    kept = error_model()
    return {
        "converged": list(converged.values()),
        "orders": _orders(table), "breakdown": _breakdown(table),
        "triple_jump_orders": _order_range(table, "yoshida4",
                                           ["signals_rel_l2", "energy_rel_error"]),
        "verlet_orders": _order_range(table, "verlet", [c for c, _ in QUANTITIES]),
        "cheapest": _cheapest(table, targets, converged),
        "answers": _answers(table, targets, converged),
        "output_interval": _output_interval(table),
        "recommended": _recommended(table, fresh, timestep_targets),
        "targets": [f"{t:g}" for t in timestep_targets],
        "fits": [{"integrator": name, "fresh": fit, "kept": kept.get(name)}
                 for name, fit in fresh.items()],
        "figures": [{"title": title, "caption": caption(name),
                     "path": str(paths.accuracy_file(root, f"{name}.png")
                                 .relative_to(Path(out).parent))}
                    for name, title in FIGURES.items()],
        "range": accuracy.ORDER_RANGE, "grid_us": config["grid"] * 1e6,
        "smallest_ns": config["timesteps"]["smallest"] * 1e9,
    }
