"""The figures across the paper's scenes (SUMMARY_FIGURES: soft-section energies; wall forces
beside the paper's wall peaks; elastic beside damped), in the project's style
(analysis.plots.style).

A figure across scenes shows the scenes whose scene files list it in their ``figures`` key
(analysis.setup.scenes.figure_scenes), so a new scene joins one by its own file.
"""

import math
import textwrap
from pathlib import Path

import numpy as np

from analysis import paths
from analysis.errors import InputError
from analysis.measure import metrics, observables
from analysis.measure.runs import RunSource
from analysis.paper.claims import PAPER_KINDS, paper_wall_peaks
from analysis.plots.style import (
    ENGINE_NAME,
    ENGINE_STYLE,
    TIME_LABEL,
    US,
    heading,
    plot_engines,
    plt,
    save,
    scene_label,
    short_labels,
    striker_text,
)
from analysis.setup.scenes import DAMPED, figure_scenes

PAPER_STYLE = {"numerical": {"color": "C1"}, "experimental": {"color": "C2"}}


def summary_figure(results: RunSource, name: str, base: Path, scenes: list[str] | None = None,
                   scenes_dir=paths.SCENES):
    """The figure across scenes of that name (a key of SUMMARY_FIGURES) of the given scenes,
    by default every scene file of scenes_dir whose figures key lists it."""
    if name not in SUMMARY_FIGURES:
        raise InputError("summary-figures", "figure", f"unknown figure '{name}'",
                         f"use one of {', '.join(SUMMARY_FIGURES)}")
    if scenes is None:
        scenes = figure_scenes(sorted(Path(scenes_dir).glob("*.yaml"))).get(name, [])
    if not scenes:
        raise InputError(scenes_dir, "figures", f"no scene file lists the figure {name}",
                         f"add {name} to the figures key of the scenes it should show")
    return SUMMARY_FIGURES[name](results, list(scenes), base)


def arrangement(scene) -> tuple:
    """What a scene is apart from its striker and run: scenes alike in it share a colour."""
    return scene.chain, scene.wall, scene.gravity, scene.added_force


def soft_energy(results: RunSource, scenes: list[str], base: Path):
    """Energy held in the PTFE sections as a fraction of the striker's energy, one panel per
    striker, one colour per chain."""
    models = {s: results.model(s) for s in scenes}
    strikers = sorted({m.scene.striker.mass for m in models.values()})
    colours = {}
    for model in models.values():
        colours.setdefault(arrangement(model.scene), f"C{len(colours) + 1}")
    fig, axes = plt.subplots(1, len(strikers), figsize=(0.6 + 3.8 * len(strikers), 3.2),
                             sharey=True, squeeze=False)
    for ax, mass in zip(axes[0], strikers, strict=True):
        for scene in (s for s in scenes if models[s].scene.striker.mass == mass):
            time_s = results.signals(scene, "reference")["time_s"].to_numpy()
            plot_engines(ax, time_s, {e: observables.soft_energy_fraction(
                models[scene], results.signals(scene, e)) for e in ENGINE_STYLE},
                color=colours[arrangement(models[scene].scene)], label=scene_label(scene))
        ax.set_title(f"{mass * 1e3:g} g striker")
        ax.set_xlabel(TIME_LABEL)
        ax.margins(x=0)
        ax.legend(fontsize=7, loc="upper right")
    axes[0, 0].set_ylabel("energy in the PTFE / striker's energy")
    heading(fig, "Energy held in the PTFE sections")
    return save(fig, base)


def wall_peaks(results: RunSource, scenes: list[str]) -> dict[str, dict[str, tuple]]:
    """scene -> engine -> (wall peak over every step (N), its time (s))."""
    return {s: {e: observables.step_wall_peak(results.trajectory(s, e)) for e in ENGINE_STYLE}
            for s in scenes}


def wall_forces(results: RunSource, scenes: list[str], base: Path):
    """Wall force of each scene on a shared time axis (strongest wall peak on top), beside a
    bar chart of the wall peaks (over every step) and the paper's."""
    peaks = wall_peaks(results, scenes)
    order = sorted(scenes, key=lambda s: -peaks[s]["lammps"][0])
    labels = dict(zip(order, short_labels(order), strict=True))
    height = 1.0 + 1.35 * len(order)  # inches
    fig = plt.figure(figsize=(10.0, height))
    grid = fig.add_gridspec(len(order), 2, width_ratios=(2.1, 1.0), wspace=0.42, hspace=0.12,
                            top=1.0 - 0.4 / height)  # 0.4 in for the panel titles
    first = None
    for i, scene in enumerate(order):
        ax = fig.add_subplot(grid[i, 0], sharex=first)
        first = first or ax
        wall_panel(results, scene, peaks[scene]["lammps"], labels[scene], ax)
        ax.tick_params(labelbottom=i == len(order) - 1)
    first.margins(x=0)
    ax.set_xlabel(TIME_LABEL)
    fig.supylabel("wall force above static (N)", x=0.06, fontsize=9)
    wall_peak_bars(fig.add_subplot(grid[:, 1]), order, peaks, labels)
    strikers = {striker_text(results.model(s)) for s in order}
    heading(fig, f"Wall force{', ' + strikers.pop() if len(strikers) == 1 else ''}: each chain, "
            "and its wall peak beside the paper's")
    return save(fig, base)


def wall_panel(results: RunSource, scene: str, peak: tuple[float, float], label: str, ax) -> None:
    """One scene's wall force, its peak over every step marked."""
    table = {e: results.signals(scene, e) for e in ENGINE_STYLE}
    plot_engines(ax, table["reference"]["time_s"].to_numpy(),
                 {e: metrics.dynamic(t["wall_N"].to_numpy()) for e, t in table.items()})
    force, when = peak
    ax.plot(when * US, force, "v", color="C3", ms=5, zorder=5)
    ax.annotate(f"peak {force:.2f} N", (when * US, force), xytext=(5, 2),
                textcoords="offset points", fontsize=7, color="C3")
    ax.set_ylim(top=1.3 * force)
    ax.text(0.99, 0.93, label, transform=ax.transAxes, ha="right", va="top", fontsize=8,
            weight="bold")
    ax.tick_params(labelsize=7)


def peak_series(scenes: list[str], peaks: dict) -> list[tuple[str, list[float], dict]]:
    """(name, wall peaks relative to the first scene's, bar style) of both codes and of the
    paper's numerical and experimental values (analysis.paper.claims.paper_wall_peaks; NaN
    where the paper gives none)."""
    top = scenes[0]
    series = [(ENGINE_NAME[e],
               [peaks[s][e][0] / peaks[top][e][0] for s in scenes],
               {"color": ENGINE_STYLE[e]["color"], "alpha": 0.8 if e == "lammps" else 0.45})
              for e in ENGINE_STYLE]
    for kind in PAPER_KINDS:
        paper = paper_wall_peaks(kind)
        series.append((f"paper, {kind}", [paper[s] / paper[top] if {s, top} <= set(paper)
                                          else math.nan for s in scenes], PAPER_STYLE[kind]))
    return series


def wall_peak_bars(ax, scenes: list[str], peaks: dict, labels: dict[str, str]) -> None:
    """Horizontal bars, the scenes from the top down: wall peaks relative to the first scene's
    (the strongest), both codes beside the paper's; each bar but the reference's (LAMMPS' to
    1e-6) labelled with its factor below the first."""
    series = peak_series(scenes, peaks)
    height = 0.8 / len(series)
    y = np.arange(len(scenes))
    for j, (name, values, style) in enumerate(series):
        ys = y + (j - (len(series) - 1) / 2) * height
        ax.barh(ys, values, height, label=name, **style)
        for i, (yj, v) in enumerate(zip(ys, values, strict=True)):
            if i > 0 and name != "reference" and not math.isnan(v):
                ax.text(v, yj, f" 1/{1 / v:.1f}", va="center", fontsize=6.5, color="0.3")
    for i in range(len(scenes)):
        if all(math.isnan(values[i]) for _, values, _ in series[2:]):
            ax.text(0.0, y[i] + height, " no value in the paper", va="center", fontsize=6.5,
                    color="0.3")
    ax.set_yticks(y, [textwrap.fill(labels[s], 14, break_long_words=False) for s in scenes],
                  fontsize=8)
    ax.set_ylim(len(scenes) - 0.5, -0.5)  # the first scene on top, room for every bar
    ax.set_xlim(0, 1.15)
    ax.set_xlabel(f"wall peak relative to {labels[scenes[0]]}\n"
                  f"({peaks[scenes[0]]['lammps'][0]:.2f} N in LAMMPS)")
    ax.set_title("Wall peak (over every step) beside the paper's", loc="left")
    ax.legend(fontsize=7, loc="lower right")


def dissipation(results: RunSource, scenes: list[str], base: Path):
    """Each elastic scene of the list beside its damped variant (<scene>_damped, also listed):
    the wall forces (both engines), and the energy held in
    the PTFE with the energy the damping has dissipated (reference, which integrates it), as
    fractions of the striker's energy; the scene with the strongest elastic wall peak first."""
    pairs = [(s, s + DAMPED) for s in scenes if not s.endswith(DAMPED) and s + DAMPED in scenes]
    if not pairs:
        raise InputError("summary-figures", "figures", "the dissipation figure needs a scene "
                         "and its damped variant <scene>_damped", "list both in the figure")
    peaks = wall_peaks(results, [s for pair in pairs for s in pair])
    pairs.sort(key=lambda pair: -peaks[pair[0]]["lammps"][0])  # strongest elastic wall peak first
    fig, axes = plt.subplots(2, len(pairs), figsize=(0.8 + 4.6 * len(pairs), 6.0),
                             squeeze=False, sharex="col")
    fig.subplots_adjust(top=0.95, hspace=0.15)
    for column, (elastic, damped) in enumerate(pairs):
        top, bottom = axes[0, column], axes[1, column]
        for scene, color, label in ((elastic, "0.45", "elastic"), (damped, "C3", "damped")):
            tables = {e: results.signals(scene, e) for e in ENGINE_STYLE}
            time_s = tables["reference"]["time_s"].to_numpy()
            plot_engines(top, time_s, {e: metrics.dynamic(t["wall_N"].to_numpy())
                                       for e, t in tables.items()}, color=color,
                         label=f"{label} (peak {peaks[scene]['lammps'][0]:.2f} N)")
            model = results.model(scene)
            plot_engines(bottom, time_s, {e: observables.soft_energy_fraction(model, t)
                                          for e, t in tables.items()}, color=color,
                         label=f"{label}: held in the PTFE")
        reference = results.signals(damped, "reference")
        bottom.plot(reference["time_s"].to_numpy() * US,
                    reference["energy_dissipated_J"].to_numpy() / results.model(damped).striker_energy(),
                    color="C3", ls="--", lw=1.2, label="damped: dissipated")
        top.set_title(scene_label(elastic))
        bottom.set_xlabel(TIME_LABEL)
        for ax in (top, bottom):
            ax.margins(x=0)
            ax.legend(fontsize=7, loc="upper right")
    axes[0, 0].set_ylabel("wall force above static (N)")
    axes[1, 0].set_ylabel("energy / striker's energy")
    heading(fig, "Elastic and damped chains: wall force, energy trapped in the PTFE and dissipated")
    return save(fig, base)


SUMMARY_FIGURES = {"soft_energy": soft_energy, "wall_forces": wall_forces,
                   "dissipation": dissipation}
