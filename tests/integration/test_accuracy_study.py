"""The accuracy study of one scene (analysis.studies.accuracy.study.study_scene) on the tiny
scene with a tiny study: what its figures and report read from each method's rows, the LAMMPS
ladder's included, and the converged record built from the sweep's own Verlet runs."""

import math

import pytest
import yaml

from analysis.measure import accuracy
from analysis.studies.accuracy import study
from analysis.studies.accuracy.figures import QUANTITIES
from tests.helpers import write_scene
from tests.integration.pipeline_run import STUDY, TINY, TINY_STUDY


@pytest.fixture(scope="module")
def tiny_study(tmp_path_factory):
    folder = tmp_path_factory.mktemp("accuracy")
    config = folder / "accuracy.yaml"
    config.write_text(yaml.safe_dump({**STUDY, "scenes": ["tiny"], **TINY_STUDY}))
    return study.study_scene(write_scene(folder, TINY), study.load_config(config))


@pytest.mark.slow
@pytest.mark.lammps
def test_every_method_carries_what_the_figures_and_report_read(tiny_study):
    """The orders figure and the report's orders table plot every quantity of every method's
    ok runs, LAMMPS' included (its signals and energy need its dumps at the grid, not only its
    log's wall peak); error against cost needs each run's wall-clock time."""
    table, _ = tiny_study
    sweep = table[table["sweep"] == "timestep"]
    for engine, integrator in [(m["engine"], m["integrator"]) for m in STUDY["methods"]]:
        ok = sweep[(sweep["engine"] == engine) & (sweep["integrator"] == integrator)
                   & (sweep["status"] == "ok")]
        assert len(ok), (engine, integrator)
        for column in [c for c, _ in QUANTITIES] + ["wall_clock_s"]:
            assert ok[column].map(math.isfinite).all(), (engine, integrator, column)


@pytest.mark.slow
@pytest.mark.lammps
def test_lammps_and_the_reference_make_the_same_wall_peak_at_the_same_timestep(tiny_study):
    """The report's sentence (wall peaks of the two engines within 1e-9 of each other): same
    scheme, same arithmetic (the reference kernel keeps LAMMPS' order of operations), so they
    differ by round-off only. 1e-9 relative: the agreement the report states (the full study
    measures 1.4e-9 over up to 2e6 steps; these runs take at most 2e4), and below the smallest
    wall-peak error here (5e-8), so what the engines share is the error, not a difference."""
    table, _ = tiny_study
    sweep = table[(table["sweep"] == "timestep") & (table["status"] == "ok")]
    ref = sweep[(sweep["engine"] == "reference") & (sweep["integrator"] == "verlet")]
    both = ref.merge(sweep[sweep["engine"] == "lammps"], on="timestep_s", suffixes=("_r", "_l"))
    assert len(both) == len(ref)
    assert both["wall_peak_N_l"].to_numpy() == pytest.approx(both["wall_peak_N_r"].to_numpy(),
                                                            rel=1e-9)


@pytest.mark.slow
@pytest.mark.lammps
def test_the_richardson_check_reuses_the_sweeps_verlet_runs(tiny_study):
    """The converged record's extrapolated wall peak is that of the sweep's own Verlet rows at
    the two Richardson timesteps (the same runs, not new ones): equal to the last digit."""
    table, converged = tiny_study
    coarse, fine = converged["richardson_verlet"]["timesteps_s"]
    verlet = table[(table["sweep"] == "timestep") & (table["engine"] == "reference")
                   & (table["integrator"] == "verlet")].set_index("timestep_s")["wall_peak_N"]
    assert converged["richardson_verlet"]["wall_peak_N"] == accuracy.richardson(
        verlet[coarse], verlet[fine], coarse / fine)
