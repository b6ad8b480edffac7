"""Each rule's code inputs are the files its step reaches (analysis.pipeline.dependencies):
editing a file replans exactly the rules whose steps can run it, in both directions."""

import ast

import pytest

from analysis import paths
from analysis.pipeline import dependencies
from analysis.pipeline.dependencies import step_files

RUNS = ("reference_run", "lammps_run")
STEPS = ("reference_run", "lammps_run", "scene_figures", "summary_figures", "accuracy_scene", "accuracy",
         "ensembles", "claims_timestep", "disagreements", "design_job", "design_rank",
         "design_ensemble", "design", "report")


def replanned(edited: str) -> set[str]:
    """The steps whose code inputs hold the file: the rules Snakemake reruns when it changes."""
    return {s for s in STEPS if edited in step_files(s)}


def test_editing_the_claims_replans_neither_the_runs_nor_the_design_search():
    touched = replanned("analysis/paper/claims.py")
    assert not touched & {*RUNS, "design_job", "design_rank", "design_ensemble"}
    assert {"report", "ensembles", "claims_timestep"} <= touched  # those that evaluate claims


def test_editing_a_caption_replans_only_what_draws_or_reports_it():
    for caption in sorted(paths.CAPTIONS.glob("*.rst")):  # the report prints these
        assert replanned(str(caption.relative_to(paths.REPO))) == {"report"}, caption.name
    # Written from each scene: the report prints them, and the Snakefile passes them to the
    # rule scene_figures as params (Snakemake reruns a rule whose params change): the rule that
    # draws them, and no run.
    scene = sorted((paths.CAPTIONS / "scene").glob("*.rst"))
    assert scene
    for caption in scene:
        assert replanned(str(caption.relative_to(paths.REPO))) == {"report"}


def test_editing_the_reference_kernel_replans_every_reference_run():
    assert "reference_run" in replanned("analysis/engines/reference.py")
    assert "lammps_run" not in replanned("analysis/engines/reference.py")


def test_editing_the_lammps_template_replans_the_lammps_runs_and_no_reference_run():
    touched = replanned("templates/chain.lmp.j2")
    assert "lammps_run" in touched and "reference_run" not in touched


def test_which_lammps_runs_is_code_of_the_steps_that_run_lammps_only():
    """analysis/engines/lammps/installation.py (the chosen LAMMPS, its syntax) replans the
    steps that run LAMMPS, and no reference run."""
    touched = replanned("analysis/engines/lammps/installation.py")
    assert {"lammps_run", "ensembles", "accuracy_scene", "design_ensemble"} <= touched
    assert not touched & {"reference_run", "design_job", "report"}


def test_a_module_named_like_a_step_is_not_that_step():
    """design_job imports the design space as `design` (the name of the step design): the
    verdict's modules, which only the step design runs, are not design_job's code."""
    assert "analysis/studies/design/results.py" in step_files("design")
    assert "analysis/studies/design/results.py" not in step_files("design_job")


def test_a_local_variable_named_like_a_step_is_not_that_step():
    """A name bound in a function (a parameter or an assignment) is never followed, even where
    a step of that name exists; a name it does not bind is."""
    code = (
        "def ensembles():\n    from analysis.paper import claims\n\n"
        "def report():\n    from analysis.report import document\n\n"
        "def step(x):\n    ensembles = 1\n    return ensembles + report()\n")
    reads = dependencies._reads(ast.parse(code).body[2])
    assert "ensembles" in reads.bound and "report" not in reads.bound
    assert (reads.names - reads.bound) & {"ensembles", "report"} == {"report"}


def test_an_unknown_step_names_the_steps():
    with pytest.raises(KeyError, match="no step 'nope'"):
        step_files("nope")
