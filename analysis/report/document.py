"""The report: report.md and the HTML report's landing page report.rst, from the claims, the
cross-code comparisons and the figures."""

import inspect
import json
import re
from pathlib import Path

from analysis import paths, provenance
from analysis.captions import caption
from analysis.files import write_json, write_text
from analysis.measure import compare, metrics, observables
from analysis.paper import claims, claims_timestep
from analysis.plots.captions import scene_caption
from analysis.report import HEADLINE, SECTIONS, html
from analysis.studies.accuracy import report as accuracy_report
from analysis.studies.design import report as design_report
from analysis.studies.disagreements import report as disagreements_report
from analysis.studies.dissipation import report as dissipation_report
from analysis.templating import render

ENGINE_NAMES = {"reference": "reference", "lammps": "LAMMPS"}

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
    """A function's docstring on one line, each constant of its module it names (an ALL-CAPS
    name: DEPARTURE) followed by its value, so the report never prints a bare name."""
    module = inspect.getmodule(function)

    def valued(match):
        value = getattr(module, match.group(0), None)
        return f"{match.group(0)} ({value:g})" if isinstance(value, int | float) else match.group(0)

    return re.sub(r"\b[A-Z][A-Z0-9_]{2,}\b", valued, " ".join(inspect.getdoc(function).split()))


def method_text(name: str, function) -> str:
    """How a quantity is measured, as the report lists it under its name: the function's
    docstring, without the name where the docstring opens with it ("Wall peak: ...")."""
    text = docstring(function)
    head, _, rest = text.partition(": ")
    return rest if head.lower() == name.lower() and rest else text


def figure(path: Path, out: Path, results=None) -> dict:
    """A figure of the report: its title (naming its scene, for a scene's figure), its caption
    (a scene's figure: written from its scene, analysis.plots.captions, which needs results;
    the others: paths.caption of its name) and its path relative to the report."""
    path = Path(path)
    name = path.stem
    words = name.replace("_", " ")
    # <root>/<scene>/figures/<name>.png is a scene's; <root>/figures/ and <root>/accuracy/ are not
    scene = path.parent.parent.name if path.parent.name == "figures" and \
        path.parent.parent != Path(out).parent else None
    text = scene_caption(results.model(scene).scene, name) if scene else caption(name)
    return {"title": f"{scene}: {words}" if scene else words, "scene": scene, "name": name,
            "caption": text, "path": str(path.relative_to(Path(out).parent))}


def timestep_check(row: dict | None) -> str:
    """A claim's change from its scenes' timesteps to half of them, as the table shows it
    (analysis.paper.claims_timestep)."""
    if row is None:
        return "not checked"
    words = f"{row['relative_change']:.1e}"
    if not row["within_tolerance"]:
        words += f" (over {claims_timestep.TOLERANCE:g}"
        words += "; the verdict changes)" if row["verdict_changes"] else ")"
    return words


def with_timestep_checks(rows: list[dict], checks: Path) -> list[dict]:
    """The claims rows with their timestep check (key ``timestep``) from claims_timestep.json,
    where the pipeline wrote it."""
    found = ({r["key"]: r for r in json.loads(checks.read_text())} if checks.is_file() else {})
    return [{**row, "timestep": timestep_check(found.get(row["key"]))} for row in rows]


def on_ensembles(rows: list[dict], record: dict | None) -> list[dict]:
    """The claims rows, each claim that uses a chaotic scene shown and decided on its
    ensembles (analysis.studies.ensembles.study): per engine the median and 10-90 % range of its
    numbers, and the verdict from the fraction of realisations in which it holds (the
    unperturbed run's verdict kept beside it)."""
    if not record:
        return rows
    by_key = {c.key: c for c in claims.CLAIMS}
    out = []
    for row in rows:
        found = record["claims"].get(row["key"])
        if not found:
            out.append(row)
            continue
        show = by_key[row["key"]].show
        shown = {}
        for engine, summary in found.items():
            q = summary["quantiles"]
            shown[engine] = (f"median {show(tuple(v[1] for v in q))}; 10-90 %: "
                             f"{show(tuple(v[0] for v in q))} to {show(tuple(v[2] for v in q))}")
        held = " and ".join(f"{s['holds_fraction']:.0%} of {s['realisations']} "
                            f"{ENGINE_NAMES[engine]}" for engine, s in found.items())
        decided = {s["verdict"] for s in found.values()}
        verdict = decided.pop() if len(decided) == 1 else "the engines' ensembles differ"
        out.append({**row, **{e: shown[e] for e in shown},
                    "verdict": f"{verdict} on the ensembles (holds in {held} realisations); "
                               f"the unperturbed run: {row['verdict']}",
                    "ensemble": found})
    return out


def lammps_ran(results, scenes: list[str]) -> list[dict]:
    """The LAMMPS that ran the scenes, each once, as their LAMMPS summaries' provenance names
    it (command, path, version, source); none for runs without summaries (held in memory)."""
    found: list[dict] = []
    if not hasattr(results, "summary"):
        return found
    for scene in scenes:
        record = results.summary(scene, "lammps").get("provenance", {}).get("lammps")
        if record and record not in found:
            found.append(record)
    return found


def context(results, scenes: list[str], figures: list[Path], out: Path) -> tuple[dict, list]:
    """The report template's context, and the claims rows (claims.json)."""
    comparisons = [results.comparison(s) for s in scenes]
    horizons = {c["scene"]: c["predictability_horizon_s"] for c in comparisons if c["chaotic"]}
    root = Path(out).parent
    ensembles = paths.ensembles_file(root, paths.ENSEMBLES_RECORD)
    record = json.loads(ensembles.read_text()) if ensembles.is_file() else None
    rows = on_ensembles(with_timestep_checks(claims.evaluate(results, set(scenes), horizons),
                                             paths.claims_timestep(root)), record)
    dissipation, rows = dissipation_report.context(results, scenes, rows)
    scene_files = [results.model(s).scene.path for s in scenes]
    calibrated = "uniform_steel_solitary" if "uniform_steel_solitary" in scenes else scenes[0]
    striker = results.model(calibrated).scene.striker
    return {
        "claims": rows, "comparisons": comparisons, "tolerance": compare.PEAK_TOLERANCE,
        "perturbation": compare.PERTURBATION, "departure": compare.DEPARTURE,
        "methods": [{"name": n, "text": method_text(n, m)} for n, m in METHODS],
        "figures": [figure(f, out, results) for f in figures],
        "not_evaluated": claims.not_evaluated(set(scenes)), "scenes": scenes,
        "dissipation": dissipation,
        "ensembles": None if record is None else {
            **record, "figure": {**figure(paths.ensembles_file(root, f"{paths.ENSEMBLES_FIGURE}.png"), out),
                                 "title": "ensembles: the bands of the wall force and the "
                                          "trapped energy", "caption": caption("ensemble_bands")}},
        "provenance": provenance.record(*scene_files, paths.MATERIALS),
        "lammps_ran": lammps_ran(results, scenes),
        "striker": {"drop_height_m": striker.drop_height or 0.0,
                    "velocity_m_s": striker.velocity},
        # the accuracy study's section, when the run source is a results folder that has it
        "accuracy": (accuracy_report.context(results.root, out) if hasattr(results, "root")
                     else None),
        # the disagreement studies' section, likewise
        "disagreements": (disagreements_report.context(results.root, out)
                          if hasattr(results, "root") else None),
        # the design study's section (`snakemake design`), when it has run
        "design": (design_report.report_context(results.root, out)
                   if hasattr(results, "root") else None),
    }, rows


def sections(ctx: dict) -> dict[str, str]:
    """The report's sections this context has (analysis.report.SECTIONS: a study that has not
    run has none), each rendered to Markdown from its template, in order."""
    present = {"dissipation": ctx["dissipation"], "accuracy": ctx["accuracy"],
               "ensembles": ctx["ensembles"], "disagreements": ctx["disagreements"],
               "design": ctx["design"]}
    return {name: render(f"report_{name}.md.j2", ctx) for name in SECTIONS
            if present.get(name, True)}


def write(results, scenes: list[str], figures: list[Path], out: Path, claims_out: Path,
          page_out: Path | None = None, pages: list[str] = ()) -> None:
    """Write the report markdown to out, the claims rows to claims_out (JSON) and, given
    page_out, the HTML report's first page (reStructuredText) and the page of each section
    named in pages beside it (analysis.paths.report_section; a section this run has not
    made says so on its page).

    results: a RunSource that also gives ``comparison(scene)`` (analysis.measure.results)."""
    ctx, rows = context(results, scenes, figures, out)
    parts = sections(ctx)
    write_json(claims_out, rows)
    write_text(out, render("report.md.j2", {**ctx, "sections": list(parts.values())}))
    if page_out is None:
        return
    root = Path(page_out).parent
    for name in pages:
        category = SECTIONS[name]
        text = parts.get(name) or (f"## {category}\n\nThis run has no {category.lower()} "
                                   "section: its study did not run on these scenes.\n")
        write_text(paths.report_section(root, name), html.page(category, text, category))
    headline = [r for key in HEADLINE for r in rows if r["key"] == key]
    write_text(page_out, render("report.rst.j2", {**ctx, "headline": headline,
                                                  "pages": [SECTIONS[n] for n in pages]}))
