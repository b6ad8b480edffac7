"""Figures of the disagreement studies (analysis.studies.disagreements.study), one per study, drawn
from the study's result (its JSON), PNG and PDF, in the style of analysis.paper.figures."""

from pathlib import Path

import numpy as np
from matplotlib.ticker import FuncFormatter, LogLocator, MaxNLocator, NullFormatter

from analysis.plots.style import plt, save, scene_label

PAPER = {"color": "C3", "lw": 0.9, "ls": ":"}   # the paper's value
PLAIN = {"color": "0.35", "lw": 0.9, "ls": "--"}  # the model's reference case
LOADING_TITLE = {"shock": "shock", "solitary": "solitary wave"}


def _title(fig, text: str) -> None:
    fig.suptitle(text, x=0.01, ha="left", fontsize="large")


def _plain_log(ax, which: str = "both") -> None:
    """Log axes labelled 1, 2, 5, 10, 20, ... (no powers of ten, no crowded minor labels)."""
    for axis in ([ax.xaxis, ax.yaxis] if which == "both" else [getattr(ax, f"{which}axis")]):
        axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
        axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        axis.set_minor_formatter(NullFormatter())


def alternating(result: dict, base: Path):
    """Each measure of protection (columns) under each striker (rows): every arrangement's
    realisations (dots), their median (bar) and the scenes' own run (cross), the double
    container's range shaded across the panel."""
    loadings, measures = result["loadings"], result["measures"]
    names = [r["name"] for r in result["readings"]]
    fig, axes = plt.subplots(len(loadings), len(measures), squeeze=False,
                             figsize=(2.3 * len(measures) + 1.6, 1.0 + 0.45 * len(names)
                                      * len(loadings)), sharey=True)
    y = np.arange(len(names))
    for row, (loading, found) in zip(axes, loadings.items(), strict=True):
        for ax, (key, m) in zip(row, measures.items(), strict=True):
            arrangements = found["arrangements"]
            double = arrangements["double_container"][key]
            if double["median"] is not None:
                ax.axvspan(double["low"] * m["scale"], double["high"] * m["scale"],
                           color="0.9", zorder=0)
            for i, name in enumerate(names):
                a = arrangements[name][key]
                values = np.array(a["values"], dtype=float) * m["scale"]
                jitter = (np.arange(values.size) / max(values.size - 1, 1) - 0.5) * 0.36
                ax.plot(values, i + jitter, ".", color="C0" if i else "k", ms=3, alpha=0.6)
                if a["median"] is not None:
                    ax.plot([a["median"] * m["scale"]] * 2, [i - 0.3, i + 0.3],
                            color="C3", lw=1.6)
                ax.plot(a["nominal"] * m["scale"], i, "x", color="k", ms=5)
            arrow = "worse →" if m["worse_when"] == "higher" else "← worse"
            ax.set_title(f"{m['short']} ({m['unit']})\n{arrow}", fontsize=8)
            ax.tick_params(labelsize=7)
            ax.grid(axis="x", color="0.93", lw=0.6)
        row[0].set_ylabel(f"{LOADING_TITLE[loading]}: "
                          f"{found['striker_mass_kg'] * 1e3:g} g striker")
    axes[0, 0].set_yticks(y, [scene_label(n) for n in names], fontsize=7)
    axes[0, 0].set_ylim(len(names) - 0.5, -0.5)
    count = result["realisations"]["count"]
    spread = result["realisations"]["striker_speed_spread"]
    fig.text(0.01, -0.01, f"dots: {count} realisations (striker speed within "
             f"±{spread * 100:g} %); "
             "red bar: their median; x: the scene's own striker speed; grey band: the double "
             "container's range", fontsize=7, ha="left", va="top")
    _title(fig, "Alternating chain against the double container: every reading, every measure")
    fig.tight_layout()
    return save(fig, base)


def gravity(result: dict, base: Path):
    """The single container's wall peak with and without gravity against the incident
    amplitude, and gravity's relative change of it and of the incident pulse."""
    points = result["points"]
    amplitude = np.array([p["incident_amplitude_N"] for p in points])
    fig, (left, right) = plt.subplots(1, 2, figsize=(9.0, 3.4))
    left.loglog(amplitude, [p["wall_peak_N"] for p in points], "o-", ms=3, color="k",
                label="with gravity")
    left.loglog(amplitude, [p["wall_peak_no_gravity_N"] for p in points], "s--", ms=3,
                color="C0", mfc="none", label="without gravity")
    left.set_ylabel("wall peak (N)")
    right.semilogx(amplitude, [100 * p["wall_peak_change"] for p in points], "o-", ms=3,
                   color="k", label="wall peak")
    right.semilogx(amplitude, [100 * p["incident_change"] for p in points], "^-", ms=3,
                   color="C2", label="incident pulse (top sensor)")
    weak = 100 * result["weak"]
    right.axhspan(-weak, weak, color="0.92", zorder=0, label=f"within ±{weak:g} % (weak)")
    right.axhline(0, color="0.6", lw=0.6)
    right.set_ylabel("change with gravity (%)")
    if result["weak_from_amplitude_N"] is not None:
        right.axvline(result["weak_from_amplitude_N"], color="C1", lw=0.9)
        right.annotate(f"weak from {result['weak_from_amplitude_N']:.1f} N",
                       (result["weak_from_amplitude_N"], -weak), xytext=(4, -12),
                       textcoords="offset points", fontsize=7, color="C1")
    for ax in (left, right):
        ax.axvline(result["paper_amplitude_N"], **PAPER,
                   label=f"the experiment's ~{result['paper_amplitude_N']:g} N")
        ax.set_xlabel("incident amplitude at the top sensor, with gravity (N)")
        ax.legend(fontsize=7)
    _plain_log(left)
    _plain_log(right, "x")
    _title(fig, f"Gravity's effect on the single container ({scene_label(result['scenes'][0])}, "
           "with and without gravity), over striker energies")
    fig.tight_layout()
    return save(fig, base)


def precompression(result: dict, base: Path):
    """The wall peak, the impulse and the pulse count at the wall against the added force,
    the plain double container's value dashed, the paper's force dotted."""
    forces = [p["added_force_N"] for p in result["points"]]
    keys = list(result["claims"])
    rows = [(keys[0], 1.0, "wall peak (N)"), (keys[1], 1e3, "force impulse (mN s)"),
            (keys[2], 1.0, "pulses at the wall")]
    fig, axes = plt.subplots(len(rows), 1, sharex=True, figsize=(6.0, 6.2))
    for ax, (key, scale, label) in zip(axes, rows, strict=True):
        values = np.array([p["claims"][key]["values"][0] for p in result["points"]]) * scale
        agrees = np.array([p["claims"][key]["holds"] for p in result["points"]])
        ax.plot(forces, values, "-", color="0.6", lw=0.8)
        ax.plot(np.array(forces)[agrees], values[agrees], "o", ms=3.5, color="C2",
                label="as the paper says")
        ax.plot(np.array(forces)[~agrees], values[~agrees], "o", ms=3.5, color="C3",
                mfc="none", label="not as the paper says")
        ax.axhline(result["points"][0]["claims"][key]["values"][1] * scale, **PLAIN,
                   label="plain double container (same timestep)")
        ax.axvline(result["paper_force_N"], **PAPER,
                   label=f"the paper's {result['paper_force_N']:g} N")
        ax.set_ylabel(label)
    # one key for the three panels, on a row of its own above them (inside, it hid data)
    fig.legend(*axes[0].get_legend_handles_labels(), loc="upper left", ncol=2, fontsize=7,
               frameon=False, bbox_to_anchor=(0.1, 0.96))
    axes[-1].yaxis.set_major_locator(MaxNLocator(integer=True))  # a count
    axes[-1].set_xlabel(f"added force on bead {', '.join(map(str, result['beads']))} (N)")
    _title(fig, "Precompressed double container against the added force (0.47 g striker)")
    fig.tight_layout(rect=(0, 0, 1, 0.92))
    return save(fig, base)


def steel_speed(result: dict, base: Path):
    """The speed in the steel (time of flight at the pulse peak) and Nesterenko's formula
    against the incident amplitude; and the speed between each sensor pair at the scene's and
    at the experiment's amplitude."""
    points = result["points"]
    amplitude = [p["amplitude_N"] for p in points]
    fig, (left, right) = plt.subplots(1, 2, figsize=(9.5, 3.6),
                                      gridspec_kw={"width_ratios": (1.6, 1.0)})
    left.loglog(amplitude, [p["speed_m_s"] for p in points], "o", ms=3.5, color="k",
                label="time of flight at the pulse peak (the claim's beads)")
    left.loglog(amplitude, [p["formula_m_s"] for p in points], "-", color="C0", lw=1,
                label="Nesterenko's formula at the peak contact force")
    for key, marker, text in (("at_measured_speed", "D", "run at the measured speed"),
                              ("at_paper_amplitude", "s", "run at the experiment's amplitude")):
        if result[key] is not None:
            left.plot(result[key]["amplitude_N"], result[key]["speed_m_s"], marker, ms=6,
                      mfc="none", color="C1", label=text)
    left.axhline(result["measured_m_s"], **PAPER, label=f"measured {result['measured_m_s']:g} m/s")
    left.axvline(result["paper_amplitude_N"], color="C2", lw=0.9, ls=":",
                 label=f"the experiment's ~{result['paper_amplitude_N']:g} N")
    left.set_xlabel("incident amplitude at the top sensor (N)")
    left.set_ylabel("wave speed in the steel (m/s)")
    left.legend(fontsize=6.5)
    _plain_log(left)
    cases = [(result["nominal"], "the scenes' striker"),
             (result["at_paper_amplitude"], "at the experiment's amplitude")]
    cases = [(c, label) for c, label in cases if c is not None]
    width = 0.8 / len(cases)
    pairs = [f"{a}-{b}" for a, b in (p["beads"] for p in cases[0][0]["pairs"])]
    for j, (case, label) in enumerate(cases):
        x = np.arange(len(pairs)) + (j - (len(cases) - 1) / 2) * width
        right.bar(x, [p["speed_m_s"] for p in case["pairs"]], width, color=f"C{j}",
                  alpha=0.7, label=f"{label} ({case['amplitude_N']:.1f} N)")
    right.axhline(result["measured_m_s"], **PAPER, label=f"measured {result['measured_m_s']:g} m/s")
    right.set_xticks(np.arange(len(pairs)), pairs)
    right.set_xlabel("sensor pair (beads)")
    right.set_ylabel("time-of-flight speed (m/s)")
    right.set_ylim(0, 1.25 * max(p["speed_m_s"] for c, _ in cases for p in c["pairs"]))
    right.legend(fontsize=6.5, loc="upper left")
    _title(fig, f"Solitary wave speed in the top steel section ({scene_label(result['scene'])}), "
           "over striker energies")
    fig.tight_layout()
    return save(fig, base)


FIGURES = {"alternating": alternating, "gravity": gravity, "precompression": precompression,
           "steel_speed": steel_speed}
