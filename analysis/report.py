"""The report: results/report.md, from the claims, the cross-code comparisons and the figures."""

import inspect
from pathlib import Path

from analysis import claims, compare, metrics
from analysis.files import write_json, write_text
from analysis.results import SCENES_DIR, Results
from analysis.templating import render

METHODS = [("Wall peak", "largest rise of the wall force above its value at t = 0."),
           ("Arrival", metrics.arrival_time), ("Pulse length", metrics.pulse_width),
           ("Train length", metrics.train_duration), ("Rise time", metrics.rise_time),
           ("Pulse count", metrics.pulse_count), ("Force impulse", metrics.impulse),
           ("Speed", metrics.speed), ("First-rebound leak", metrics.first_rebound_leak),
           ("Speed formula", claims.speed_between), ("Trapped energy", claims.late_soft_fraction)]


def _method_text(item) -> str:
    return item if isinstance(item, str) else " ".join(inspect.getdoc(item).split())


def write(results_root: Path, scenes: list[str], figures: list[Path], out: Path,
          scenes_dir: Path = SCENES_DIR) -> None:
    """Write the report markdown to out and the claims table beside it (claims.json)."""
    out = Path(out)
    results = Results(results_root, scenes_dir)
    comparisons = [results.comparison(s) for s in scenes]
    horizons = {c["scene"]: c["predictability_horizon_s"] for c in comparisons if c["chaotic"]}
    rows = claims.evaluate(results, set(scenes), horizons)
    calibrated = "uniform_steel_solitary" if "uniform_steel_solitary" in scenes else scenes[0]
    striker = results.model(calibrated).scene.striker
    context = {
        "claims": rows, "comparisons": comparisons, "tolerance": compare.PEAK_TOLERANCE,
        "methods": [{"name": n, "text": _method_text(m)} for n, m in METHODS],
        "figures": [{"title": Path(f).stem.replace("_", " "),
                     "path": str(Path(f).relative_to(out.parent))} for f in figures],
        "striker": {"drop_height_m": striker.drop_height or 0.0,
                    "velocity_m_s": striker.velocity},
    }
    write_json(out.with_name("claims.json"), rows)
    write_text(out, render("report.md.j2", context))
