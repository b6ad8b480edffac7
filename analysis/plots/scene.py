"""One scene's figures: the force-time stack of its sensors and wall (the paper's figures 1
and 2), and the space-time map of its contact forces, of the engines a run source has (both,
or one) in the project's style (analysis.plots.style)."""

import math
from pathlib import Path

import numpy as np
from matplotlib.colors import PowerNorm

from analysis.measure import metrics
from analysis.measure.runs import RunSource
from analysis.plots.style import (
    ENGINE_NAME,
    SCENE_FORMATS,
    TIME_LABEL,
    US,
    heading,
    plot_engines,
    plt,
    round_down,
    save,
    scale_bar,
    scene_label,
    striker_text,
)

QUIET = 0.02       # a stack is quiet once every curve stays within 2 % of its largest force
ZOOM_BELOW = 0.6   # a stack gets a zoomed panel when its signal ends before 60 % of the run
FORCES, SPACE_TIME = "forces", "space_time"  # the figures' file stems


def scene_figures(results: RunSource, scene: str, out_dir: Path, horizon: float | None = None,
                  space_time_engine: str | None = "lammps") -> list[Path]:
    """The force stack (horizon: a chaotic scene's predictability horizon, s, marked) and the
    space-time map of one engine (none if None) in out_dir, FORCES.png and SPACE_TIME.png."""
    drawn = force_stack(results, scene, Path(out_dir) / FORCES, horizon)
    if space_time_engine is not None:
        drawn += space_time(results, scene, Path(out_dir) / SPACE_TIME, space_time_engine)
    return drawn


def stack_columns(model) -> list[tuple[str, str]]:
    """(signal column, label) of every sensor from the top down, then the wall."""
    columns = [(f"{name}_N", f"{name}\nbead {bead}, {model.material[bead]}")
               for name, bead in sorted(model.scene.sensors.items(), key=lambda kv: kv[1])]
    return [*columns, ("wall_N", "wall")]


def stack_spacing(curves: list[np.ndarray]) -> tuple[float, float]:
    """(scale bar, spacing) of a stack (curves from the top down), in N. The spacing between
    neighbouring baselines is at least 10 % above the largest rise of a curve below the top
    one plus the deepest dip of a curve above the bottom one, so no two curves cross (the top
    one may rise as far as it likes), rounded up to a whole number of the round number below
    a third of it; the scale bar is the round number below half the spacing."""
    below = curves[1:] or curves
    above = curves[:-1] or curves
    rise = max(float(c.max()) for c in below)
    dip = max(max(-float(c.min()), 0.0) for c in above)
    need = 1.1 * max(rise + dip, 1e-12)
    unit = round_down(need / 3)
    spacing = math.ceil(need / unit * (1 - 1e-12)) * unit
    return round_down(spacing / 2), spacing


def zoom_end(time_s: np.ndarray, curves: list[np.ndarray], horizon: float | None) -> float | None:
    """Where a stack's zoomed panel ends (s): at the predictability horizon, or where every
    curve falls QUIET for good if that is earlier; None if that is past ZOOM_BELOW of the run
    (the whole run is then the view worth reading)."""
    level = QUIET * max(float(np.abs(c).max()) for c in curves)
    loud = np.flatnonzero((np.abs(np.vstack(curves)) > level).any(axis=0))
    end = float(time_s[loud[-1]]) if loud.size else float(time_s[-1])
    if horizon is not None:
        end = min(end, horizon)
    return end if 0.0 < end < ZOOM_BELOW * time_s[-1] else None


def draw_stack(ax, time_s, curves: dict[str, list[np.ndarray]], spacing: float,
               end: float) -> None:
    """Every curve (engine -> curves from the top down) up to time end (s), offset by spacing."""
    shown = time_s <= end * (1 + 1e-9)
    count = len(next(iter(curves.values())))
    for i in range(count):
        offset = (count - 1 - i) * spacing
        plot_engines(ax, time_s[shown], {e: c[i][shown] for e, c in curves.items()}, offset)
    ax.set_xlim(0, end * US)
    ax.set_xlabel(TIME_LABEL)
    ax.set_yticks([])
    for side in ("left", "right", "top"):
        ax.spines[side].set_visible(False)


def label_curves(ax, labels: list[str], spacing: float, ylabel: str) -> None:
    """Each curve's name left of ax at its baseline (in place of y ticks), and the y label
    left of the names."""
    texts = [ax.text(-0.015, (len(labels) - 1 - i) * spacing, label,
                     transform=ax.get_yaxis_transform(), ha="right", va="bottom", fontsize=8,
                     linespacing=1.1) for i, label in enumerate(labels)]
    renderer = ax.figure.canvas.get_renderer()
    widest = max(t.get_window_extent(renderer).width for t in texts)
    ax.set_ylabel(ylabel)
    ax.yaxis.set_label_coords(-0.03 - widest / ax.get_window_extent(renderer).width, 0.5)


def force_stack(results: RunSource, scene: str, base: Path, horizon: float | None = None):
    """Dynamic force at every sensor (top to bottom) and at the wall, stacked, of every
    engine the source has; a chaotic scene's predictability horizon (s) is marked, and the
    part before it (or before the signals fall quiet) gets a zoomed panel."""
    model = results.model(scene)
    columns = stack_columns(model)
    engines = results.engines(scene)
    tables = {e: results.signals(scene, e) for e in engines}
    lead = engines[0]  # the reference where it is there: spacing and zoom follow its curves
    time_s = tables[lead]["time_s"].to_numpy()
    curves = {e: [metrics.dynamic(t[c].to_numpy()) for c, _ in columns] for e, t in tables.items()}
    bar, spacing = stack_spacing(curves[lead])
    zoom = zoom_end(time_s, curves[lead], horizon)
    ends = [float(time_s[-1])] + ([zoom] if zoom else [])
    fig, axes = plt.subplots(1, len(ends), sharey=True, squeeze=False,
                             figsize=(4.2 + 3.6 * len(ends), 1.2 + 0.9 * len(columns)),
                             gridspec_kw={"wspace": 0.22})
    for ax, end in zip(axes[0], ends, strict=True):
        draw_stack(ax, time_s, curves, spacing, end)
        scale_bar(ax, bar)
    label_curves(axes[0, 0], [label for _, label in columns], spacing,
                 f"force above static (N), baselines {spacing:g} N apart")
    mark_zoom(axes[0], horizon, zoom)
    heading(fig, f"{scene_label(scene)}: sensor and wall forces ({striker_text(model)})",
            engines)
    return save(fig, base, SCENE_FORMATS)


def mark_zoom(axes, horizon: float | None, zoom: float | None) -> None:
    """On the whole run (axes[0]): the predictability horizon (s) and the zoomed span, said in
    its title; the zoomed panel (axes[1]) says what it holds."""
    full, notes = axes[0], []
    if horizon is not None:
        full.axvline(horizon * US, color="C3", lw=0.9, ls=":")
        notes.append(f"red dotted: the predictability horizon, {horizon * 1e3:.2f} ms")
    if zoom:
        full.axvspan(0, zoom * US, color="0.92", zorder=0)
        notes.append("shaded: zoomed at right")
        axes[1].set_title("before the predictability horizon" if zoom == horizon else
                          f"until the signals fall quiet\n(for good under {QUIET:.0%} of the "
                          "largest force)", loc="left")
    if notes:
        full.set_title("the whole run\n" + "; ".join(notes), loc="left")


def space_time(results: RunSource, scene: str, base: Path, engine: str = "lammps"):
    """Contact force along the chain against time: trapping shows as bright bands held
    between the section interfaces."""
    model, traj = results.model(scene), results.trajectory(scene, engine)
    fig, ax = plt.subplots(figsize=(6.5, 3.6))
    image = space_time_panel(ax, model, traj, None)
    fig.colorbar(image, ax=ax, label="contact force above static (N)")
    ax.set_title(f"{scene_label(scene)}: contact forces along the chain ({ENGINE_NAME[engine]}; "
                 "dotted: section interfaces)")
    return save(fig, base, SCENE_FORMATS)


def above_static(model, traj) -> np.ndarray:
    return np.clip(traj.contact_force_N - model.static_contact_force, 0.0, None)


def space_time_panel(ax, model, traj, vmax: float | None):
    """One space-time map (contacts down, time across) on ax, to vmax (N; default its own
    largest force); returns the image for a colour bar."""
    force = above_static(model, traj)
    image = ax.imshow(force.T, aspect="auto", origin="upper", cmap="inferno",
                      norm=PowerNorm(0.4, vmin=0.0, vmax=force.max() if vmax is None else vmax),
                      extent=(0, traj.time_s[-1] * US, model.n_beads - 0.5, -0.5))
    for span in model.sections[1:]:
        ax.axhline(span.first_bead - 1, color="c", lw=0.6, ls=":")
    ax.set_xlabel(TIME_LABEL)
    ax.set_ylabel("contact (0 = striker / bead 1)")
    return image
