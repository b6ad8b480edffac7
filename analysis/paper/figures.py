"""Figures (matplotlib, PNG and PDF): force-time stacks in the style of the paper's figures
1 and 2, space-time maps of the contact forces, soft-section energies, wall forces."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import PowerNorm  # noqa: E402

from analysis.engines.trajectory import ENGINES  # noqa: E402
from analysis.files import atomic_write  # noqa: E402
from analysis.measure import metrics, observables  # noqa: E402
from analysis.measure.runs import RunSource  # noqa: E402

US = 1e6  # s -> us
plt.rcParams.update({"font.size": 9, "axes.titlesize": 10, "figure.dpi": 150,
                     "savefig.bbox": "tight", "pdf.fonttype": 42})
ENGINE_STYLE = {"lammps": {"color": "C0", "lw": 1.2, "label": "LAMMPS"},
                "reference": {"color": "k", "lw": 0.7, "ls": "--", "label": "reference"}}


SCENE_FORMATS = ("png",)  # a scene's own figures: PNG only (a PDF of 10^5 points costs 0.4 s)


def save(fig, base: Path, formats=("png", "pdf")) -> list[Path]:
    """Write base.<format> for each format; return the paths."""
    paths = [Path(f"{base}.{ext}") for ext in formats]
    for path in paths:
        atomic_write(path, lambda p, fmt=path.suffix[1:]: fig.savefig(p, format=fmt))
    plt.close(fig)
    return paths


def force_stack(results: RunSource, scene: str, base: Path, horizon: float | None = None):
    """Dynamic force at every sensor (top to bottom) and at the wall, stacked with an offset,
    both codes overlaid; a chaotic scene's predictability horizon (s) is marked."""
    model = results.model(scene)
    columns = [(f"{name}_N", f"{name} (bead {bead}, {model.material[bead]})")
               for name, bead in sorted(model.scene.sensors.items(), key=lambda kv: kv[1])]
    columns.append(("wall_N", "wall"))
    # LAMMPS first, so the thin dashed reference is drawn over it and both stay visible.
    tables = {e: results.signals(scene, e) for e in reversed(ENGINES)}
    span = max(metrics.dynamic(tables["reference"][c].to_numpy()).max() for c, _ in columns)
    step = 1.1 * span
    fig, ax = plt.subplots(figsize=(6.5, 1.2 + 1.0 * len(columns)))
    for i, (column, label) in enumerate(columns):
        offset = (len(columns) - 1 - i) * step
        for engine, table in tables.items():
            ax.plot(table["time_s"] * US, metrics.dynamic(table[column].to_numpy()) + offset,
                    **{**ENGINE_STYLE[engine], "label": ENGINE_STYLE[engine]["label"] if i == 0
                       else None})
        ax.text(1.01, offset, label, transform=ax.get_yaxis_transform(), va="bottom", fontsize=8)
    if horizon is not None:
        ax.axvline(horizon * US, color="C3", lw=0.8, ls=":")
        ax.text(horizon * US, 1.0, " predictability horizon", color="C3", fontsize=7,
                transform=ax.get_xaxis_transform(), va="top")
    ax.set_xlabel("time (us)")
    ax.set_ylabel(f"force above static (N), curves offset by {step:.3g} N")
    ax.set_title(f"{scene}: sensor and wall forces")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_xlim(0, tables["reference"]["time_s"].iloc[-1] * US)
    return save(fig, base, SCENE_FORMATS)


def space_time(results: RunSource, scene: str, base: Path, engine: str = "lammps"):
    """Contact force along the chain against time: trapping shows as bright bands held
    between the section interfaces."""
    model, traj = results.model(scene), results.trajectory(scene, engine)
    force = traj.contact_force_N - model.static_contact_force
    force = np.clip(force, 0.0, None)
    fig, ax = plt.subplots(figsize=(6.5, 3.6))
    image = ax.imshow(force.T, aspect="auto", origin="upper", cmap="inferno",
                      norm=PowerNorm(0.4, vmin=0.0, vmax=force.max()),
                      extent=(0, traj.time_s[-1] * US, model.n_beads - 0.5, -0.5))
    for span in model.sections[1:]:
        ax.axhline(span.first_bead - 1, color="c", lw=0.6, ls=":")
    fig.colorbar(image, ax=ax, label="contact force above static (N)")
    ax.set_xlabel("time (us)")
    ax.set_ylabel("contact (0 = striker / bead 1)")
    ax.set_title(f"{scene}: contact forces along the chain ({engine})")
    return save(fig, base, SCENE_FORMATS)


SOFT_ENERGY_SCENES = ["single_container_solitary", "double_container_solitary",
                      "single_container_shock", "double_container_shock"]
WALL_SCENES = ["uniform_steel_solitary", "single_container_solitary", "double_container_solitary",
               "double_container_precompressed_solitary"]
# The figures across scenes, and the scenes each needs (the pipeline makes a figure only when
# all its scenes are selected).
SUMMARY_FIGURES = {"soft_energy": SOFT_ENERGY_SCENES, "wall_forces": WALL_SCENES}


def summary_figure(results: RunSource, name: str, base: Path):
    """The figure across scenes of that name (a key of SUMMARY_FIGURES)."""
    return {"soft_energy": soft_energy, "wall_forces": wall_forces}[name](results, base)


def soft_energy(results: RunSource, base: Path):
    """Energy held in the PTFE sections as a fraction of the striker's energy."""
    fig, axes = plt.subplots(1, 2, figsize=(7.5, 3.0), sharey=True)
    for scene in SOFT_ENERGY_SCENES:
        ax = axes[0 if scene.endswith("solitary") else 1]
        for engine in reversed(ENGINES):
            t = results.signals(scene, engine)["time_s"] * US
            style = ENGINE_STYLE[engine]
            ax.plot(t, observables.soft_energy_fraction(results.model(scene), results.signals(scene, engine)),
                    color="C1" if scene.startswith("double") else "C2", lw=style["lw"],
                    ls=style.get("ls", "-"),
                    label=f"{scene.split('_')[0]} ({style['label']})")
    for ax, title in zip(axes, ["solitary (0.47 g)", "shock (63 g)"], strict=True):
        ax.set_title(title)
        ax.set_xlabel("time (us)")
        ax.legend(fontsize=7)
    axes[0].set_ylabel("energy in PTFE / striker energy")
    return save(fig, base)


def wall_forces(results: RunSource, base: Path, engine: str = "lammps"):
    """Dynamic wall force of the uniform, single, double and precompressed double chains."""
    fig, ax = plt.subplots(figsize=(6.5, 3.2))
    for i, scene in enumerate(WALL_SCENES):
        table = results.signals(scene, engine)
        ax.plot(table["time_s"] * US, metrics.dynamic(table["wall_N"].to_numpy()),
                color=f"C{i}", lw=1.0, label=scene.removesuffix("_solitary"))
    ax.set_xlabel("time (us)")
    ax.set_ylabel("wall force above static (N)")
    ax.set_yscale("symlog", linthresh=1.0)
    ax.set_title(f"Wall force, solitary loading ({engine})")
    ax.legend(fontsize=8)
    return save(fig, base)
