"""The project's figure style (matplotlib, PNG and PDF), shared by every figure.

Stacks read as the paper's figures 1 and 2: each curve is a force above its static value,
shifted by a round force per curve, with a scale bar in place of y ticks. Where both codes
are drawn, LAMMPS is a wide pale band and the reference a thin black line over it: where the
codes agree the line runs inside its band, where they part (a chaotic scene after its
predictability horizon) the band shows without its line. One code alone (a user's run in
one engine) is a plain line in its colour.
"""

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.legend import Legend  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.transforms import offset_copy  # noqa: E402

from analysis.files import atomic_write  # noqa: E402

US = 1e6  # s -> µs
TIME_LABEL = "time (µs)"
plt.rcParams.update({"font.size": 9, "axes.titlesize": 9, "figure.dpi": 150,
                     "savefig.bbox": "tight", "pdf.fonttype": 42})
# Where the two codes overlap: LAMMPS a wide pale band, the reference a thin black line drawn
# over it (agreement: a line inside its band; disagreement: a band without its line).
ENGINE_NAME = {"lammps": "LAMMPS", "reference": "reference"}
ENGINE_STYLE = {"lammps": {"color": "C0", "lw": 2.6, "alpha": 0.5, "label": "LAMMPS (wide)"},
                "reference": {"color": "k", "lw": 0.6, "label": "reference (thin line)"}}
# One engine alone: a plain line (a pale band with no line over it reads as a blur)
SOLO_STYLE = {"lammps": {"color": "C0", "lw": 0.8, "label": "LAMMPS"},
              "reference": {"color": "k", "lw": 0.8, "label": "reference"}}
ROUND = (1.0, 2.0, 2.5, 5.0)  # the mantissas of a round force (offsets, scale bars)
SCENE_FORMATS = ("png",)  # a scene's own figures: PNG only (a PDF of 10^5 points costs 0.4 s)


def save(fig, base: Path, formats=("png", "pdf")) -> list[Path]:
    """Write base.<format> for each format; return the paths."""
    written = [Path(f"{base}.{ext}") for ext in formats]
    for path in written:
        atomic_write(path, lambda p, fmt=path.suffix[1:]: fig.savefig(p, format=fmt))
    plt.close(fig)
    return written


def round_down(value: float) -> float:
    """The largest round number (1, 2, 2.5 or 5 times a power of ten) at or below value > 0."""
    power = 10.0 ** math.floor(math.log10(value) + 1e-12)
    return max(m * power for m in ROUND if m * power <= value * (1 + 1e-12))


def scene_label(name: str) -> str:
    return name.replace("_", " ")


def short_labels(names: list[str]) -> list[str]:
    """Scene labels without the words all of them end with ("_solitary"), when there are
    several."""
    words = [name.split("_") for name in names]
    tail = 0
    while len(names) > 1 and all(len(w) > tail + 1 for w in words) and \
            len({tuple(w[len(w) - tail - 1:]) for w in words}) == 1:
        tail += 1
    return [" ".join(w[:len(w) - tail]) for w in words]


def striker_text(model) -> str:
    return f"{model.scene.striker.mass * 1e3:g} g striker"


def engine_styles(engines) -> dict[str, dict]:
    """The style of each engine drawn, in drawing order: ENGINE_STYLE where both are drawn,
    else the one engine's SOLO_STYLE."""
    if set(engines) >= set(ENGINE_STYLE):
        return ENGINE_STYLE
    return {e: SOLO_STYLE[e] for e in engines}


def plot_engines(ax, time_s: np.ndarray, series: dict[str, np.ndarray], offset: float = 0.0,
                 color: str | None = None, label: str | None = None) -> None:
    """The engines' series (engine -> values at time_s: both, or one) on ax, time in µs, in
    engine_styles; color (LAMMPS' line or band) and label (on the first drawn) name a scene
    among several."""
    for i, (engine, style) in enumerate(engine_styles(series).items()):
        ax.plot(time_s * US, series[engine] + offset,
                **{**style, **({"color": color} if color and engine == "lammps" else {}),
                   "label": label if i == 0 else None})


def heading(fig, title: str, engines=tuple(ENGINE_STYLE)) -> None:
    """The figure's title at the top left, and on a row of its own under it, at the right,
    which style is which code (of the engines drawn)."""
    handles = [Line2D([], [], **style) for style in engine_styles(engines).values()]
    fig.add_artist(Legend(fig, handles, [h.get_label() for h in handles], fontsize=7, ncol=2,
                          frameon=False, loc="lower right", bbox_to_anchor=(0.98, 1.0)))
    fig.text(0.02, 1.0, title, ha="left", va="bottom", fontsize="large",
             transform=offset_copy(fig.transFigure, fig=fig, y=24, units="points"))


def scale_bar(ax, length: float) -> None:
    """A vertical force bar of length (N) just right of ax, from the bottom baseline up."""
    x = 1.02
    ax.plot([x, x], [0.0, length], color="k", lw=1.5, transform=ax.get_yaxis_transform(),
            clip_on=False, solid_capstyle="butt")
    ax.text(x + 0.012, length / 2, f"{length:g} N", transform=ax.get_yaxis_transform(),
            va="center", ha="left", fontsize=8)
