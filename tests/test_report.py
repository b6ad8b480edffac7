"""The report: what it quotes comes from the code (docstrings, constants), its tables from
the runs and comparisons it is given."""

import json
from dataclasses import replace

from analysis.engines import reference
from analysis.measure import compare, observables
from analysis.measure.runs import MemoryRuns
from analysis.paper import report
from analysis.pipeline.steps import write_signals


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
    assert report.docstring(observables.wall_peak) in text         # a method, quoted
    assert f"1 + {compare.PERTURBATION:g}" in text                 # the constant, not prose
    assert f"]({name}/figures/forces.png)" in text                 # relative to the report
    assert json.loads(claims_out.read_text()) == []                # no paper scene: no claim
