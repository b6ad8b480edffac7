"""The report's section on the claims that disagree with the paper: one subsection per study of
analysis.studies.disagreements.study, from its result (results/disagreements/<study>.json): the
numbers as tables, the figure with its caption, and the study's own conclusion."""

import json
from pathlib import Path

from analysis import paths
from analysis.captions import caption

ORDER = ("alternating", "gravity", "precompression", "steel_speed")  # as the claims table


def _range(entry: dict, scale: float, digits: int) -> str:
    """A measure's median [low-high] over the realisations, and the scene's own run."""
    if entry["median"] is None:
        return "n/a"
    f = f".{digits}f"
    text = (f"{entry['median'] * scale:{f}} [{entry['low'] * scale:{f}}-"
            f"{entry['high'] * scale:{f}}] ({entry['nominal'] * scale:{f}})")
    return text + (f", {entry['missing']} n/a" if entry["missing"] else "")


DIGITS = {"N": 2, "mN s": 3, "µs": 0, "%": 1}


def _mark(found: dict | None) -> str:
    """Whether the alternating chain protects worse than the double container by a measure."""
    if found is None:
        return ""
    if found["worse"] is None:
        return " n/a"
    if found["every_realisation"]:
        return " **worse in every realisation**"
    return " worse (median)" if found["worse"] else " better (median)"


def alternating(result: dict) -> dict:
    measures = result["measures"]
    tables = []
    for loading, found in result["loadings"].items():
        rows = []
        for reading in result["readings"]:
            name = reading["name"]
            compared = found["compared"].get(name)
            rows.append({"arrangement": reading["label"], "cells": [
                _range(found["arrangements"][name][m], measures[m]["scale"],
                       DIGITS.get(measures[m]["unit"], 3))
                + _mark(compared[m] if compared else None) for m in measures]})
        tables.append({"loading": loading, "scenes": found["scenes"],
                       "striker_g": found["striker_mass_kg"] * 1e3, "rows": rows})
    return {"tables": tables,
            "measures": [{"label": m["label"], "unit": m["unit"],
                          "worse_when": m["worse_when"]} for m in measures.values()],
            "realisations": result["realisations"]}


def gravity(result: dict) -> dict:
    rows = [{"factor": f"{p['energy_factor']:.3g}", "speed": f"{p['striker_speed_m_s']:.3f}",
             "incident": f"{p['incident_amplitude_N']:.2f} / {p['incident_amplitude_no_gravity_N']:.2f}",
             "incident_change": f"{p['incident_change'] * 100:+.2f} %",
             "wall": f"{p['wall_peak_N']:.2f} / {p['wall_peak_no_gravity_N']:.2f}",
             "wall_change": f"{p['wall_peak_change'] * 100:+.1f} %",
             "verdict": p["verdict"].split(":")[0]} for p in result["points"]]
    start = result["weak_from_amplitude_N"]
    return {"rows": rows, "weak": f"{result['weak'] * 100:g} %",
            "weak_from": "not within the sweep" if start is None else
            f"{start:.1f} N incident ({result['weak_from_energy_factor']:.2f}x the striker energy)"}


def precompression(result: dict) -> dict:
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


def steel_speed(result: dict) -> dict:
    checks = {"at_measured_speed": "run at the measured speed (interpolated)",
              "at_paper_amplitude": "run at the experiment's amplitude (interpolated)"}
    points = [(p, "the scenes' striker" if p["energy_factor"] == 1.0 else "")
              for p in result["points"]]
    points += [(result[k], label) for k, label in checks.items() if result[k] is not None]
    rows = [{"factor": f"{p['energy_factor']:.3g}", "note": note,
             "amplitude": f"{p['amplitude_N']:.2f}", "speed": f"{p['speed_m_s']:.0f}",
             "formula": f"{p['formula_m_s']:.0f}", "verdict": p["verdict"].split(" (")[0]}
            for p, note in sorted(points, key=lambda pn: pn[0]["energy_factor"])]
    cases = [(result["nominal"], "the scenes' striker")]
    if result["at_paper_amplitude"] is not None:
        cases.append((result["at_paper_amplitude"], "the experiment's amplitude"))
    pairs = [{"beads": f"{a}-{b}",
              "speeds": [f"{case['pairs'][i]['speed_m_s']:.0f}" for case, _ in cases]}
             for i, (a, b) in enumerate(p["beads"] for p in result["nominal"]["pairs"])]
    return {"rows": rows, "pairs": pairs,
            "cases": [f"{label} ({case['amplitude_N']:.2f} N)" for case, label in cases],
            "formula_force": f"{result['formula_force_N']:.2f}"}


FORMAT = {"alternating": alternating, "gravity": gravity, "precompression": precompression,
          "steel_speed": steel_speed}


def context(root, out: Path) -> dict | None:
    """The section's template context: per study that has run, its result, its numbers as
    the tables show them, its figure and caption; None when no study has run."""
    found = {}
    for name in ORDER:
        path = paths.disagreement(root, name)
        if not path.is_file():
            continue
        result = json.loads(path.read_text())
        found[name] = {"result": result, "shown": FORMAT[name](result),
                       "figure": str(paths.disagreement(root, name, "png")
                                     .relative_to(Path(out).parent)),
                       "caption": caption(name)}
    if not found:
        return None
    return {"studies": found, "runs": sum(s["result"]["runs"] for s in found.values()),
            "wall_clock_s": sum(s["result"]["wall_clock_s"] for s in found.values())}
