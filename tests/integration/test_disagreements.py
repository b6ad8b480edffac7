"""The disagreements step: every study on its paper scenes (a small configuration) with its
figures, and the report section showing each conclusion (the measurements, conclusions and
configuration errors: tests/unit/test_disagreements.py)."""

import math
from dataclasses import replace
from pathlib import Path

import pytest

from analysis import paths
from analysis.engines import reference
from analysis.measure import compare, observables
from analysis.measure.runs import MemoryRuns
from analysis.pipeline import steps
from analysis.report import document as report
from analysis.studies import disagreements
from analysis.studies.disagreements import report as disagreements_report
from tests.unit.test_disagreements import TINY, write_config


class Runs(MemoryRuns):
    """Runs in memory, their comparisons, and a results root on disk (where the studies wrote)."""

    def __init__(self, root, comparisons):
        super().__init__()
        self.root, self.comparisons = Path(root), comparisons

    def comparison(self, scene):
        return self.comparisons[scene]


@pytest.mark.slow
def test_the_step_writes_every_study_and_the_report_shows_each_conclusion(tmp_path, make_model):
    config = write_config(tmp_path, TINY)
    results = tmp_path / "results"
    times = steps.disagreements(config, results)
    assert set(times) == set(disagreements.STUDIES)
    # a report of one small scene, whose results root holds the studies
    model = make_model(wall={"material": "steel316"})
    traj = reference.simulate(model)
    summary = steps.write_signals(model, traj, tmp_path / "run")
    table = observables.signals(model, traj)
    runs = Runs(results, {model.scene.name: compare.compare(table, table, table, summary,
                                                            summary)})
    runs.add(model, traj)
    runs.add(model, replace(traj, engine="lammps"))
    out = results / "report.md"
    report.write(runs, [model.scene.name], [], out, results / "claims.json")
    text = out.read_text()
    assert "## Where the model and the paper disagree, examined" in text
    assert text.index("## Where the model and the paper disagree") < text.index("## Figures")
    section = disagreements_report.context(results, out)
    for name, study in section["studies"].items():
        assert (results / study["figure"]).stat().st_size > 1000
        assert paths.disagreement(results, name, "pdf").is_file()
        assert f"**Conclusion.** {study['result']['conclusion']}" in text
        assert study["caption"] and study["caption"] in text
        assert math.isfinite(study["result"]["wall_clock_s"])
    # one table row per sweep point
    assert text.count("| 0.3 |") == 1 and "2.38 (the paper's)" in text
