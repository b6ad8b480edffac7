"""The report: what it quotes comes from the code (docstrings, constants), its tables from
the runs and comparisons it is given."""

import json
from dataclasses import replace

from analysis import paths
from analysis.engines import reference
from analysis.measure import compare, observables
from analysis.measure.runs import MemoryRuns
from analysis.pipeline.steps import write_signals
from analysis.plots.captions import scene_caption
from analysis.report import document as report


class Runs(MemoryRuns):
    def __init__(self, comparisons):
        super().__init__()
        self.comparisons = comparisons

    def comparison(self, scene):
        return self.comparisons[scene]


def test_report_quotes_the_code_and_lists_every_scene(make_model, tmp_path):
    model = make_model(wall={"material": "steel316"})
    name = model.scene.name
    traj = reference.simulate(model)
    summary = write_signals(model, traj, tmp_path / "run")
    table = observables.signals(model, traj)
    record = compare.compare(table, table, table, summary, summary)
    runs = Runs({name: record})
    runs.add(model, traj)
    runs.add(model, replace(traj, engine="lammps"))
    figure = tmp_path / "results" / name / "figures" / "forces.png"
    out, claims_out = tmp_path / "results/report.md", tmp_path / "results/claims.json"
    report.write(runs, [name], [figure], out, claims_out)
    text = out.read_text()
    assert f"| {name} | " in text                                  # the cross-code row
    assert report.method_text("Sampled wall peak", observables.wall_peak) in text  # quoted
    assert f"1 + {compare.PERTURBATION:g}" in text                 # the constant, not prose
    assert f"]({name}/figures/forces.png)" in text                 # relative to the report
    assert json.loads(claims_out.read_text()) == []                # no paper scene: no claim
    # a subset run: every claim is listed by name as not evaluated, with the scenes it needs
    assert "Not evaluated in this run" in text
    assert "Wall force of the uniform steel chain, solitary loading: needs uniform_steel_solitary" in text
    # the figure's heading names its scene, its caption follows it
    caption = scene_caption(runs.model(name).scene, "forces")  # written from the scene
    assert f"### {name}: forces" in text and caption in text and name.replace("_", " ") in caption.lower()
    # the provenance section names the scene file it was computed from
    assert f"`{model.scene.path}`: `" in text


def test_report_page_is_valid_restructured_text_and_the_tables_are_pages(make_model, tmp_path):
    """report.rst (the HTML report's first page) renders without a docutils warning, and each
    section asked for is an HTML page of its own, its tables HTML tables."""
    import docutils.core
    import docutils.utils
    model = make_model(wall={"material": "steel316"})
    name = model.scene.name
    traj = reference.simulate(model)
    summary = write_signals(model, traj, tmp_path / "run")
    table = observables.signals(model, traj)
    runs = Runs({name: compare.compare(table, table, table, summary, summary)})
    runs.add(model, traj)
    runs.add(model, replace(traj, engine="lammps"))
    out, page = tmp_path / "results/report.md", tmp_path / "results/report.rst"
    report.write(runs, [name], [], out, tmp_path / "results/claims.json", page,
                 ["claims", "cross_code", "design", "provenance"])
    strict = {"report_level": docutils.utils.Reporter.WARNING_LEVEL,
              "halt_level": docutils.utils.Reporter.WARNING_LEVEL}  # a warning raises
    html = docutils.core.publish_string(page.read_text(), writer="html",
                                        settings_overrides=strict)
    assert b"Where to look" in html and b"Claims" in html
    pages = {n: paths.report_section(tmp_path / "results", n).read_text()
             for n in ("claims", "cross_code", "design", "provenance")}
    assert "<table>" in pages["claims"] and "Not evaluated" in pages["claims"]
    assert "<table>" in pages["cross_code"] and "Provenance" in pages["provenance"]
    assert "no design section" in pages["design"]  # asked for, not run: the page says so
