"""The ensembles' figure: each scene's wall-force envelope and soft-section energy over its
realisations, both engines."""

from pathlib import Path

import numpy as np

from analysis.plots.style import ENGINE_NAME, TIME_LABEL, US, plt, save
from analysis.studies.ensembles.study import ENVELOPE_WINDOW


def ensemble_bands(bands: dict, scenes: list[str], horizons: dict[str, float], base: Path):
    """The ensembles (analysis.studies.ensembles.study): for each scene, the envelope of the dynamic
    wall force and the energy in its soft sections over the realisations, each engine's
    10-90 % range shaded with its median (the reference grey and black, LAMMPS blue); a
    chaotic scene's horizon (of the unperturbed run) marked."""
    if not scenes:
        fig, ax = plt.subplots(figsize=(6, 1.2))
        ax.text(0.5, 0.5, "no chaotic scene in this run: no ensemble", ha="center",
                va="center", color="0.4")
        ax.set_axis_off()
        return save(fig, base)
    style = {"reference": ("0.6", "k"), "lammps": ("C0", "C0")}
    fig, axes = plt.subplots(len(scenes), 2, figsize=(10, 1.9 * len(scenes) + 0.6),
                             squeeze=False)
    labels = (f"wall force, max over\n{ENVELOPE_WINDOW * US:.0f} µs (N)", "energy in PTFE /\nstriker's")
    for row, scene in zip(axes, scenes, strict=True):
        for ax, key, label in zip(row, ("wall_envelope_N", "soft_fraction"), labels,
                                  strict=True):
            for engine, (fill, line) in style.items():
                found = bands.get((scene, engine))
                if found is None or np.isnan(found[key]["median"]).all():
                    continue
                b, t = found[key], found[key]["time_s"] * US
                ax.fill_between(t, b["low"], b["high"], color=fill, alpha=0.35, lw=0,
                                label=f"{ENGINE_NAME[engine]} 10-90 %")
                ax.plot(t, b["median"], color=line, lw=0.7, label=f"{ENGINE_NAME[engine]} median")
            if not ax.lines:
                ax.text(0.5, 0.5, f"{scene}: no PTFE section", transform=ax.transAxes,
                        ha="center", va="center", color="0.4")
                ax.set_axis_off()
                continue
            if scene in horizons and ax.lines:
                ax.axvline(horizons[scene] * US, color="C3", lw=0.9, ls=":",
                           label="predictability horizon")
            ax.set_ylabel(label)
            ax.set_title(scene, loc="left")
    for ax in axes[-1]:
        ax.set_xlabel(TIME_LABEL)
    handles, names = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, names, loc="upper center", ncol=5, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.985))
    return save(fig, base)
