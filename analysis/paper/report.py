"""The report: report.md, from the claims, the cross-code comparisons and the figures."""

import inspect
from pathlib import Path

from analysis.files import write_json, write_text
from analysis.measure import compare, metrics, observables
from analysis.paper import accuracy_report, claims
from analysis.templating import render

# How each quantity is measured: the report quotes these functions' docstrings.
METHODS = [("Wall peak", observables.step_wall_peak),
           ("Sampled wall peak", observables.wall_peak),
           ("Arrival", metrics.arrival_time), ("Pulse length", metrics.pulse_width),
           ("Train length", metrics.train_duration), ("Rise time", metrics.rise_time),
           ("Pulse count", metrics.pulse_count), ("Force impulse", metrics.impulse),
           ("Speed", metrics.speed), ("First-rebound leak", metrics.first_rebound_leak),
           ("Speed formula", claims.speed_between), ("Trapped energy", claims.late_soft_fraction),
           ("Predictability horizon", compare.predictability_horizon)]


def docstring(function) -> str:
    """A function's docstring on one line."""
    return " ".join(inspect.getdoc(function).split())


def context(results, scenes: list[str], figures: list[Path], out: Path) -> tuple[dict, list]:
    """The report template's context, and the claims rows (claims.json)."""
    comparisons = [results.comparison(s) for s in scenes]
    horizons = {c["scene"]: c["predictability_horizon_s"] for c in comparisons if c["chaotic"]}
    rows = claims.evaluate(results, set(scenes), horizons)
    calibrated = "uniform_steel_solitary" if "uniform_steel_solitary" in scenes else scenes[0]
    striker = results.model(calibrated).scene.striker
    return {
        "claims": rows, "comparisons": comparisons, "tolerance": compare.PEAK_TOLERANCE,
        "perturbation": compare.PERTURBATION, "departure": compare.DEPARTURE,
        "methods": [{"name": n, "text": docstring(m)} for n, m in METHODS],
        "figures": [{"title": Path(f).stem.replace("_", " "),
                     "path": str(Path(f).relative_to(Path(out).parent))} for f in figures],
        "striker": {"drop_height_m": striker.drop_height or 0.0,
                    "velocity_m_s": striker.velocity},
        # the accuracy study's section, when the run source is a results folder that has it
        "accuracy": (accuracy_report.context(results.root, out) if hasattr(results, "root")
                     else None),
    }, rows


def write(results, scenes: list[str], figures: list[Path], out: Path, claims_out: Path) -> None:
    """Write the report markdown to out and the claims rows to claims_out (JSON).

    results: a RunSource that also gives ``comparison(scene)`` (analysis.pipeline.results)."""
    ctx, rows = context(results, scenes, figures, out)
    write_json(claims_out, rows)
    write_text(out, render("report.md.j2", ctx))
