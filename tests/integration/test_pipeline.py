"""The Snakemake pipeline: the real Snakefile's plan, lint and SLURM profile; plans of small
workspaces (bad configurations, figures across scenes, bad scene names); and the session's one
end-to-end run (tests/integration/pipeline_run.py), which the last tests read: the tiny scene
by the default target and the tiny design study by the target design in both engines, each
rule's code inputs against the modules its step imported, a second run with nothing to do,
and the plan after an edit."""

import importlib.util
import json
from pathlib import Path
from subprocess import CompletedProcess

import pytest
import yaml

from analysis import paths
from analysis.paths import REPO
from analysis.pipeline.dependencies import module_file
from tests.helpers import snakemake
from tests.integration.pipeline_run import STUDY, TINY, PipelineRun, workspace

pytestmark = pytest.mark.pipeline

_SPEC = importlib.util.spec_from_file_location("pipeline_benchmark", REPO / "benchmarks/pipeline.py")
pipeline_benchmark = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(pipeline_benchmark)

N_SCENES = len(list((REPO / "inputs/scenes").glob("*.yaml")))


def _runs_planned() -> int:
    """The scenes a full plan runs: the paper's, and the design study's written scenes when
    its results exist (the report then has a design section, so the plan includes them)."""
    from analysis.studies.design import space as design
    if not (paths.design_dir(REPO / "results") / "design.json").is_file():
        return N_SCENES
    return N_SCENES + sum(map(len, design.written_names(design.load_config()).values()))


def _job_count(output: str, rule: str) -> int:
    for line in output.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[0] == rule:
            return int(parts[1])
    raise AssertionError(f"rule {rule} not in the plan:\n{output}")


# ---- the real Snakefile ----------------------------------------------------------------------

def test_dry_run_plans_every_scene(repo_dry_run):
    for rule in ("reference_run", "lammps_run"):  # reference_run: and its twin; lammps_run:
        # then the comparison and the figures
        assert _job_count(repo_dry_run, rule) == _runs_planned()
    assert _job_count(repo_dry_run, "accuracy_scene") == len(STUDY["scenes"])
    assert _job_count(repo_dry_run, "accuracy") == 1
    assert _job_count(repo_dry_run, "disagreements") == 1  # one job for the four studies
    assert _job_count(repo_dry_run, "report") == 1
    assert _job_count(repo_dry_run, "summary_figures") == 3  # soft_energy, wall_forces, dissipation


def test_lint_is_clean():
    result = snakemake("--lint")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Congratulations" in result.stdout + result.stderr


def test_slurm_profile_dry_run():
    result = snakemake("-n", "--forceall", "--quiet", "rules", "--profile", "profiles/slurm")
    assert result.returncode == 0, result.stderr
    assert _job_count(result.stdout + result.stderr, "lammps_run") == _runs_planned()


# ---- workspaces --------------------------------------------------------------------------------

def _plan(work: Path, *args) -> CompletedProcess:
    return snakemake("-n", *args, cwd=work, env={"PYTHONPATH": str(work)})


@pytest.mark.parametrize("config,words", [({"scenes": ["nope"]}, "unknown scene(s) nope"),
                                          ({"scenes": "all", "extra": 1}, "extra")])
def test_bad_pipeline_config_is_a_clear_error(tmp_path, config, words):
    work = workspace(tmp_path, config, {"tiny": TINY})
    result = _plan(work)
    assert result.returncode != 0
    assert words in result.stdout + result.stderr
    assert not (work / "results").exists()


@pytest.fixture(scope="module")
def plan_beside_bad_scenes(tmp_path_factory):
    """The plan (--keep-going) of a workspace whose one good scene (tiny) lists the figure
    wall_forces in its own figures key, beside three bad scene files: a name with a space, an
    unknown figure, a negative mass (one Snakefile read for the tests below)."""
    bad_mass = {**TINY, "name": "bad_mass",
                "chain": [{**TINY["chain"][0], "mass": -1}, *TINY["chain"][1:]]}
    work = workspace(tmp_path_factory.mktemp("plan"), {"scenes": "all"},
                     {"tiny": {**TINY, "figures": ["wall_forces"]},
                      "bad_figure": {**TINY, "name": "bad_figure", "figures": ["wall_force"]},
                      "bad_mass": bad_mass})
    (work / "inputs/scenes/my scene.yaml").write_text(yaml.safe_dump({**TINY, "name": "my scene"}))
    result = _plan(work, "--keep-going", "--quiet", "rules")
    assert result.returncode == 0, result.stderr
    assert not (work / "results").exists()
    return result.stdout + result.stderr


def test_a_scene_joins_a_figure_across_scenes_by_its_own_figures_key(plan_beside_bad_scenes):
    assert _job_count(plan_beside_bad_scenes, "summary_figures") == 1  # wall_forces


def test_each_bad_scene_file_is_named_in_one_line_and_the_others_still_plan(
        plan_beside_bad_scenes):
    """The Snakefile leaves a bad scene out of the run instead of stopping at parse time, so
    with --keep-going the other scenes' runs complete."""
    lines = [ln for ln in plan_beside_bad_scenes.splitlines() if ln.startswith("error: ")]
    assert len(lines) == 3, lines
    assert any("inputs/scenes/my scene.yaml" in ln and "rename the file" in ln for ln in lines)
    assert any(ln.startswith("error: inputs/scenes/bad_figure.yaml: figures[0]: 'wall_force' "
                             "is not one of") for ln in lines)
    assert any(ln.startswith("error: inputs/scenes/bad_mass.yaml: chain[0].mass: ")
               and "; fix: " in ln for ln in lines)
    assert sum(ln.endswith("; this scene is not run") for ln in lines) == 3
    # tiny still runs, in both engines
    assert _job_count(plan_beside_bad_scenes, "reference_run") == 1
    assert _job_count(plan_beside_bad_scenes, "lammps_run") == 1


# ---- one end-to-end run, read by the tests below ----------------------------------------------

@pytest.fixture(scope="session")
def pipeline_run(pipeline_in_background) -> PipelineRun:
    """The session's one pipeline run (tests/integration/pipeline_run.py), started by
    tests/conftest.py at the session's first test."""
    return pipeline_in_background.result()


@pytest.mark.slow
@pytest.mark.lammps
def test_the_default_target_runs_the_tiny_scene_in_both_engines_and_reports_it(pipeline_run):
    results = pipeline_run.work / "results"
    comparison = json.loads((results / "tiny/comparison.json").read_text())
    assert comparison["wall_peak_agrees"] and not comparison["chaotic"]
    report = (results / "report.md").read_text()
    assert "| tiny |" in report and "figures/forces.png" in report
    for figure in ("forces", "space_time"):  # PNG only (figures.SCENE_FORMATS)
        assert (results / f"tiny/figures/{figure}.png").stat().st_size > 1000
    rows = (results / "accuracy/accuracy.csv").read_text()
    assert rows.count("\ntiny,") >= 8  # the sweeps ran (3 methods, tolerance, intervals)


@pytest.mark.slow
@pytest.mark.lammps
def test_every_module_a_step_imported_is_among_its_rules_code_inputs(pipeline_run):
    rules = {row["rule"]: (row["shellcmd"], set(row["input-file(s)"].split(",")))
             for row in pipeline_run.summary}
    steps_seen = set()
    for path in pipeline_run.imports.glob("*.json"):
        recorded = json.loads(path.read_text())
        step = recorded["step"]
        steps_seen.add(step)
        command = f"python -m analysis {step.replace('_', '-')} "
        matching = [r for r, (shell, _) in rules.items() if shell.startswith(command)]
        assert matching, f"no rule runs {command!r}"
        for rule in matching:
            inputs = rules[rule][1]
            missing = [m for m in recorded["modules"]
                       if str(module_file(m).relative_to(REPO)) not in inputs]
            assert not missing, f"rule {rule} lacks code inputs {missing}"
    assert {"reference_run", "lammps_run", "accuracy_scene", "accuracy", "report",
            "design_job", "design_rank", "design_ensemble", "design"} <= steps_seen


@pytest.mark.slow
@pytest.mark.lammps
def test_every_job_leaves_its_benchmark_and_the_summary_counts_them_per_rule(pipeline_run):
    results = pipeline_run.work / "results"
    table = pipeline_benchmark.jobs(results)
    ran = {row["rule"] for row in pipeline_run.summary} - {"all"}
    assert ran <= set(table["rule"]), f"rules without a benchmark: {ran - set(table['rule'])}"
    rules = pipeline_benchmark.per_rule(table, pipeline_benchmark.warm_steps(results))
    assert (rules["source"] == "sampled").all()  # no warm server here: modules are recorded
    lammps_runs = len(list(results.glob("*/lammps/trajectory.h5md")))  # the tiny scene's, the design's
    assert rules.loc["lammps_run", "jobs"] == lammps_runs and (table["wall_s"] > 0).all()
    # the span, from the first job's start to the last one's end, holds the longest job
    assert table["wall_s"].max() <= pipeline_benchmark.span_s(table)
    loops = pipeline_benchmark.lammps_loops(results)
    assert loops["lammps"][0] == lammps_runs  # one loop line per LAMMPS run of a scene
    assert f"| lammps_run | {lammps_runs} |" in pipeline_benchmark.markdown(rules, table, loops)


def test_the_summary_takes_cpu_and_memory_from_the_warm_log_when_it_holds_every_job(tmp_path):
    """A rule whose every job the warm interpreter's log lists gets its exact CPU seconds and
    peak memory from there; one it lists fewer times (an earlier invocation's jobs) keeps
    Snakemake's sampled figures, marked in the table."""
    import pandas as pd
    table = pd.DataFrame([
        {"rule": "reference_run", "job": "a", "wall_s": 1.0, "cpu_s": 0.1, "max_rss_mb": 14.0, "end": 10.0},
        {"rule": "reference_run", "job": "b", "wall_s": 1.0, "cpu_s": 0.1, "max_rss_mb": 14.0, "end": 11.0},
        {"rule": "lammps_run", "job": "a", "wall_s": 5.0, "cpu_s": 0.2, "max_rss_mb": 15.0, "end": 16.0}])
    log = paths.log(tmp_path, "warm")
    log.parent.mkdir(parents=True)
    log.write_text("warm: serving on /x for pid 1\n"
                   "warm: done pid 2 step reference-run status 0 cpu_s 0.250 peak_mb 210.0\n"
                   "warm: done pid 3 step reference-run status 0 cpu_s 0.500 peak_mb 212.5\n")
    rules = pipeline_benchmark.per_rule(table, pipeline_benchmark.warm_steps(tmp_path))
    assert rules.loc["reference_run", ["cpu_s", "max_rss_mb", "source"]].tolist() == [
        0.75, 212.5, "warm"]
    assert rules.loc["lammps_run", ["cpu_s", "source"]].tolist() == [0.2, "sampled"]
    text = pipeline_benchmark.markdown(rules, table, {})
    assert "| reference_run | 2 | 2.0 | 1.0 | 0.8 | 212 |" in text  # exact: no mark
    assert "| lammps_run | 1 | 5.0 | 5.0 | 0.2* | 15* |" in text


def test_the_summary_sums_lammps_loop_time_from_the_steps_logs(tmp_path):
    """LAMMPS' own loop time, per step, from the line the runner writes for each run (and
    nothing from other lines that name steps and seconds)."""
    line = "lammps: {}: {} steps in {} s (its loop time; log.lammps shows the energies)\n"
    for path, text in ((paths.log(tmp_path, "ensembles"),
                        line.format("a", 1000, 2.5) + line.format("b", 1000, 0.5)
                        + "reference (verlet): a: 1000 steps of 1e-08 s in 0.05 s\n"),
                       (paths.log(tmp_path, "lammps", "a"), line.format("a", 10, 1.25)),
                       (paths.log(tmp_path, "report"), "nothing of LAMMPS\n")):
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    loops = pipeline_benchmark.lammps_loops(tmp_path)
    assert loops == {"ensembles": (2, 3.0), "lammps": (1, 1.25)}
    import pandas as pd
    table = pd.DataFrame([{"rule": "lammps_run", "job": "a", "wall_s": 5.0, "cpu_s": 0.2,
                           "max_rss_mb": 15.0, "end": 16.0}])
    text = pipeline_benchmark.markdown(pipeline_benchmark.per_rule(
        table, pipeline_benchmark.warm_steps(tmp_path)), table, loops)
    assert text.endswith("3 runs, 4 s (ensembles 2 runs 3 s, lammps 1 run 1 s).")


@pytest.mark.slow
@pytest.mark.lammps
def test_a_second_run_has_nothing_to_do(pipeline_run):
    again = pipeline_run.again
    assert again.returncode == 0 and "Nothing to be done" in again.stdout + again.stderr


@pytest.mark.slow
@pytest.mark.lammps
def test_editing_the_dump_reader_replans_the_lammps_runs_and_what_follows_not_the_reference_runs(
        pipeline_run):
    planned = {row["rule"] for row in pipeline_run.summary if row["plan"] == "update pending"}
    assert {"lammps_run", "accuracy_scene", "report"} <= planned
    assert "reference_run" not in planned


@pytest.mark.slow
@pytest.mark.lammps
def test_the_design_study_runs_through_the_pipeline_in_both_engines(pipeline_run):
    """The target design on the tiny study: its jobs, the merge, the written scenes run by the
    normal rules in both engines, the ensembles and the verdict."""
    design = pipeline_run.work / "results/design"
    record = json.loads((design / "design.json").read_text())
    rows = (design / "ranking.csv").read_text().strip().splitlines()
    assert len(rows) == 1 + 2 * 5  # a header, the five best of each loading
    solitary = record["loadings"]["solitary"]
    for r in solitary["ranking"]:
        # the same equations at the same timestep: only round-off parts the engines up to the
        # horizon (1e-12 on the paper's scenes; AGREE_REL is 1e-6)
        assert r["agree_to_horizon"] and r["relative_difference_within_horizon"] < 1e-9
        assert r["reference_reduction_vs_uniform_steel"] > 1.0  # PTFE beads lower the peak
    shock = record["ensembles"]["design_shock_01"]
    assert len(shock["reference"]["wall_peak_N"]) == 4 and len(shock["lammps"]["wall_peak_N"]) == 2
    assert len(record["paragraph"]) >= 4
    # the maps are drawn: this figure is 777 kB; the same 2 x 2 axes left empty are 49 kB
    assert (design / "space_time.png").stat().st_size > 200_000
