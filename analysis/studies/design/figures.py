"""The design search's figure: the best arrangement's space-time map beside the double
container's, per loading."""

from pathlib import Path

from analysis.measure.runs import RunSource
from analysis.plots.scene import above_static, space_time_panel
from analysis.plots.style import ENGINE_NAME, SCENE_FORMATS, plt, save


def design_space_time(results: RunSource, pairs: list[tuple[str, str]], base: Path,
                      engine: str = "lammps"):
    """Per loading (a row), the design search's best arrangement beside the double
    container, on one colour scale per row: where each holds the pulse."""
    fig, axes = plt.subplots(len(pairs), 2, figsize=(12, 3.8 * len(pairs)), squeeze=False,
                             layout="constrained")
    for row, names in zip(axes, pairs, strict=True):
        data = [(results.model(n), results.trajectory(n, engine)) for n in names]
        vmax = max(above_static(m, t).max() for m, t in data)
        for ax, name, (model, traj) in zip(row, names, data, strict=True):
            image = space_time_panel(ax, model, traj, vmax)
            blocks = "-".join(f"{s.material[0].upper()}{s.last_bead - s.first_bead + 1}"
                              for s in model.sections)
            ax.set_title(f"{name}: {blocks}", fontsize=10)
        fig.colorbar(image, ax=row.tolist(), label="contact force above static (N)")
    fig.suptitle(f"Best arrangement (left) beside the double container (right), {ENGINE_NAME[engine]}; "
                 "dotted: section interfaces")
    return save(fig, base, SCENE_FORMATS)
