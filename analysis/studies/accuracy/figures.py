"""Figures of the accuracy study (analysis.studies.accuracy.study): error against
wall-clock time, error against timestep (the observed orders), and the sampled wall peak
against the output interval."""

from pathlib import Path

import numpy as np
import pandas as pd

from analysis.measure import accuracy
from analysis.plots.style import plt, save

METHOD_STYLE = {("reference", "verlet"): {"color": "k", "marker": "o", "ms": 3,
                                          "label": "reference, velocity Verlet"},
                ("lammps", "verlet"): {"color": "C0", "marker": "s", "ms": 5, "mfc": "none",
                                       "label": "LAMMPS, velocity Verlet"},
                ("reference", "yoshida4"): {"color": "C2", "marker": "^", "ms": 3,
                                            "label": "reference, 4th-order triple jump"},
                ("reference", "adaptive"): {"color": "C3", "marker": "D", "ms": 3,
                                            "label": "reference, adaptive DOP853"}}
QUANTITIES = [("wall_peak_rel_error", "wall-peak relative error"),
              ("signals_rel_l2", "signals relative L2"),
              ("energy_rel_error", "largest energy error / striker energy")]


def _methods(rows: pd.DataFrame):
    for key, style in METHOD_STYLE.items():
        group = rows[(rows["engine"] == key[0]) & (rows["integrator"] == key[1])]
        if len(group):
            yield key, style, group


def _sweeps(table: pd.DataFrame, scene: str) -> pd.DataFrame:
    """The timestep and tolerance sweeps of a scene (the runs that trade cost for error)."""
    return table[(table["scene"] == scene) & table["sweep"].isin(["timestep", "tolerance"])]


def _floor(values: pd.Series) -> np.ndarray:
    """Errors for a log axis: exact zeros (a peak hit to the last digit) drawn at 1e-16."""
    return np.maximum(values.to_numpy(dtype=float), 1e-16)


def _mark_targets(ax, targets) -> None:
    for target in targets:
        ax.axhline(target, color="0.5", lw=0.7, ls=":")
        ax.text(1.0, target, f" {target:g}", transform=ax.get_yaxis_transform(), fontsize=7,
                va="center", color="0.4")


def _grid(scenes, columns=1, width=4.2, height=3.0):
    rows = len(scenes)
    fig, axes = plt.subplots(rows, columns, figsize=(width * columns, height * rows),
                             squeeze=False)
    return fig, axes


def error_vs_cost(table: pd.DataFrame, targets, base: Path):
    """Wall-peak error and signals error against wall-clock time, per scene; a cross at the top
    edge marks a method's first broken-down run."""
    scenes = list(dict.fromkeys(table["scene"]))
    fig, axes = _grid(scenes, columns=2, width=4.0, height=3.0)
    for i, scene in enumerate(scenes):
        for j, (column, label) in enumerate(QUANTITIES[:2]):
            ax = axes[i, j]
            for _, style, group in _methods(_sweeps(table, scene)):
                ok = group[group["status"] == "ok"]
                ax.loglog(ok["wall_clock_s"], _floor(ok[column]), lw=1, **style)
                bad = group[group["status"] != "ok"]
                if len(bad):
                    ax.plot(bad["wall_clock_s"], np.ones(len(bad)), "x",
                            color=style["color"], ms=6)
            _mark_targets(ax, targets)
            ax.set_ylim(1e-11, 3.0)
            ax.set_title(f"{scene}", fontsize=8)
            ax.set_xlabel("wall-clock time of the run (s)")
            ax.set_ylabel(label)
    axes[0, 0].legend(fontsize=6, loc="lower left")
    fig.suptitle("Error against cost (x: first broken-down run)", y=1.0)
    fig.tight_layout()
    return save(fig, base)


def orders(table: pd.DataFrame, base: Path):
    """Error against timestep per scene and quantity, each method's observed order in its
    legend (slope over accuracy.ORDER_RANGE, shaded)."""
    scenes = list(dict.fromkeys(table["scene"]))
    fig, axes = _grid(scenes, columns=len(QUANTITIES), width=3.3, height=2.6)
    sweep = table[table["sweep"] == "timestep"]
    for i, scene in enumerate(scenes):
        for j, (column, label) in enumerate(QUANTITIES):
            ax = axes[i, j]
            ax.axhspan(*accuracy.ORDER_RANGE, color="0.93", zorder=0)
            for _, style, group in _methods(sweep[sweep["scene"] == scene]):
                ok = group[group["status"] == "ok"]
                p = accuracy.observed_order(ok["timestep_s"], ok[column])
                ax.loglog(ok["timestep_s"], _floor(ok[column]), lw=1,
                          **{**style, "label": f"{style['label']}: p = {p:.2f}"})
            ax.set_ylim(1e-15, 3.0)
            ax.set_title(f"{scene}", fontsize=7)
            ax.set_xlabel("timestep (s)")
            ax.set_ylabel(label, fontsize=7)
            ax.legend(fontsize=5, loc="lower right")
    fig.suptitle("Observed order: error against timestep (shaded: the range the slope is "
                 "fitted over)", y=1.0)
    fig.tight_layout()
    return save(fig, base)


def output_interval(table: pd.DataFrame, base: Path):
    """The sampled wall peak's error against the output interval, beside the error of the wall
    peak over every step of the same runs."""
    rows = table[table["sweep"] == "output_interval"]
    fig, ax = plt.subplots(figsize=(5.0, 3.4))
    for k, (scene, group) in enumerate(rows.groupby("scene", sort=False)):
        color = f"C{k}"
        ax.loglog(group["output_interval_s"], _floor(group["sampled_wall_peak_rel_error"]),
                  "o-", color=color, ms=3, lw=1, label=f"{scene}: over the samples")
        ax.loglog(group["output_interval_s"], _floor(group["wall_peak_rel_error"]), "--",
                  color=color, lw=0.8, label=f"{scene}: over every step")
    ax.set_xlabel("output interval (s)")
    ax.set_ylabel("wall-peak relative error")
    ax.set_title(f"Wall peak against output interval (timestep "
                 f"{rows['timestep_s'].iloc[0]:g} s)", fontsize=9)
    ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    return save(fig, base)


def cost_vs_n(costs: pd.DataFrame, base: Path):
    """Time per step and peak memory against chain length (benchmarks/scale.py, no output)."""
    sizes = costs[costs["section"] == "size"]
    fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(8.0, 3.2))
    styles = {("reference", 1): ("k", "o", "reference"), ("lammps", 1): ("C0", "s", "LAMMPS, 1 rank"),
              ("lammps", 2): ("C1", "^", "LAMMPS, 2 MPI ranks")}
    for (engine, ranks), (color, marker, label) in styles.items():
        g = sizes[(sizes["engine"] == engine) & (sizes["ranks"] == ranks)].sort_values("n_bodies")
        if g.empty:
            continue
        ax_t.loglog(g["n_bodies"], g["s_per_step"], marker=marker, color=color, ms=4, lw=1,
                    label=label)
        ax_m.semilogx(g["n_bodies"], g["peak_rss"] / 2**20, marker=marker, color=color, ms=4,
                    lw=1, label=label)
    ax_t.set_xlabel("bodies in the chain")
    ax_t.set_ylabel("time per step (s)")
    ax_m.set_xlabel("bodies in the chain")
    ax_m.set_ylabel("peak memory of the run (MiB)")
    ax_t.legend(fontsize=7)
    fig.suptitle("Cost against chain length (uniform steel chain, no output)", fontsize=9)
    fig.tight_layout()
    return save(fig, base)


def write_all(table: pd.DataFrame, config: dict, costs: pd.DataFrame, out: Path) -> list[Path]:
    out = Path(out)
    return (error_vs_cost(table, config["targets"], out / "error_vs_cost")
            + orders(table, out / "orders") + output_interval(table, out / "output_interval")
            + cost_vs_n(costs, out / "cost_vs_n"))
