"""The study of the claim precompression_peak: the precompressed double container's wall peak.

The paper says its magnetic precompression reduces the force on the wall. The study sweeps the
added force on the precompressed double container's top bead and reads, at each force, the
precompression claims (the wall peak; the impulse, the quantity the paper names; the pulse
count) against the plain double container run at the same timestep.
"""

import numpy as np

from analysis import paths
from analysis.plots.style import plt
from analysis.studies.disagreements.common import (
    PAPER,
    claims_named,
    count_ticks,
    evenly_spaced,
    finish,
    holds,
    load_scene,
    simulate,
    spans,
    with_added_force,
)

# The claim examined, and the other precompression claims whose measures it reads.
CLAIMS = claims_named("precompression_peak", "precompression_impulse", "precompression_pulses")
PLAIN = {"color": "0.35", "lw": 0.9, "ls": "--"}  # the model's reference case, in the figure


def run(config: dict, scenes_dir=paths.SCENES) -> dict:
    """The precompression claims (wall peak, impulse, pulse count: their scenes, measures and
    verdicts) at each added force of the sweep on the precompressed double container's top
    bead, against the plain double container run at the same timestep."""
    claim = CLAIMS[0]
    pre_name, plain_name = claim.scenes
    pre = load_scene(pre_name, scenes_dir)
    # the plain container at the precompressed one's timestep: at 0 N the two are one model
    plain = load_scene(plain_name, scenes_dir).with_run(timestep=pre.run.timestep)
    plain_run = simulate(plain)
    points = []
    for force in evenly_spaced(config["forces"], keep=pre.added_force.force):
        pressed = simulate(with_added_force(pre, force))
        found = {}
        for c in CLAIMS:
            values = tuple(float(v) for v in c.measure(pressed, plain_run))
            verdict = c.verdict(values)
            found[c.key] = {"values": list(values), "verdict": verdict, "holds": holds(verdict)}
        points.append({"added_force_N": force, "claims": found})
    result = {"claim": claim.key, "statement": claim.statement,
              "claims": {c.key: c.statement for c in CLAIMS},
              "scenes": [pre_name, plain_name], "timestep_s": pre.run.timestep,
              "beads": list(pre.added_force.beads), "paper_force_N": pre.added_force.force,
              "points": points, "runs": 1 + len(points)}
    result["conclusion"] = conclusion(result)
    return result


def conclusion(result: dict) -> str:
    """At which added forces the wall peak is below the plain container's, whether the
    paper's force is among them, and where the impulse (the quantity the paper names) is lower."""
    keys = list(result["claims"])
    peak_key, impulse_key = keys[0], keys[1]
    forces = [p["added_force_N"] for p in result["points"]]
    paper = result["paper_force_N"]
    at = {p["added_force_N"]: p["claims"] for p in result["points"]}
    plain = at[forces[0]][peak_key]["values"][1]
    lower = [at[f][peak_key]["holds"] for f in forces]
    impulse = [at[f][impulse_key]["holds"] for f in forces]
    where = spans(forces, lower, "N")
    best = min(forces, key=lambda f: at[f][peak_key]["values"][0])
    text = (f"Over added forces of {forces[0]:g}-{forces[-1]:g} N the wall peak is below the "
            f"plain container's {plain:.2f} N at {where}")
    if any(lower):
        text += f" (lowest {at[best][peak_key]['values'][0]:.2f} N at {best:g} N)"
    text += (f", {'and' if at[paper][peak_key]['holds'] else 'not'} at the paper's {paper:g} N "
             f"(a peak of {at[paper][peak_key]['values'][0]:.2f} N), while the impulse is lower at "
             f"{spans(forces, impulse, 'N')}")
    if at[paper][peak_key]["holds"]:
        return text + ": the paper's added force reconciles the wall peak with the paper."
    own = (" and at the paper's own force the reduction the paper names, of the impulse, holds"
           if at[paper][impulse_key]["holds"] else
           " and at the paper's own force the impulse is not lower either")
    if lower[-1]:
        first = forces[max((i for i, low in enumerate(lower) if not low), default=-1) + 1]
        return (text + f": an added force from {first:g} N up, above the paper's, reconciles the "
                f"wall peak with the paper,{own}.")
    if any(lower):
        return text + f": only added forces of {where} reconcile the wall peak with the paper,{own}."
    return text + f": no added force swept reconciles the wall peak with the paper,{own}."


def figure(result: dict, base):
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
    count_ticks(axes[-1].yaxis)
    axes[-1].set_xlabel(f"added force on bead {', '.join(map(str, result['beads']))} (N)")
    return finish(fig, "Precompressed double container against the added force (0.47 g striker)",
                  base, rect=(0, 0, 1, 0.92))


def table(result: dict) -> dict:
    """The report's table: per added force, the wall peak, impulse and pulse count (marked
    where the claim does not hold), and the plain double container's."""
    keys = list(result["claims"])
    plain = result["points"][0]["claims"]

    def cell(found: dict, scale: float, fmt: str) -> str:
        return f"{found['values'][0] * scale:{fmt}}" + ("" if found["holds"] else " (no)")

    rows = []
    for p in result["points"]:
        c = p["claims"]
        rows.append({"force": f"{p['added_force_N']:g}"
                              + (" (the paper's)" if p["added_force_N"] == result["paper_force_N"]
                                 else ""),
                     "peak": cell(c[keys[0]], 1.0, ".3f"), "impulse": cell(c[keys[1]], 1e3, ".3f"),
                     "pulses": cell(c[keys[2]], 1.0, ".0f")})
    return {"rows": rows, "claims": list(result["claims"].values()),
            "plain": {"peak": f"{plain[keys[0]]['values'][1]:.3f}",
                      "impulse": f"{plain[keys[1]]['values'][1] * 1e3:.3f}",
                      "pulses": f"{plain[keys[2]]['values'][1]:.0f}"},
            "timestep_ns": result["timestep_s"] * 1e9}
