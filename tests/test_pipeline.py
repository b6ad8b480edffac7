"""Tier 4: the Snakemake pipeline: dry runs, lint, the SLURM profile, a tiny end-to-end run,
and the proof that each rule's code inputs hold every module its step imports."""

import json
import shutil

import pytest
import yaml

from analysis.cli import RECORD_MODULES
from analysis.paths import REPO
from analysis.pipeline.dependencies import module_file
from tests.helpers import snakemake

pytestmark = pytest.mark.pipeline

N_SCENES = len(list((REPO / "inputs/scenes").glob("*.yaml")))


def _runs_planned() -> int:
    """The scenes a full plan runs: the paper's, and the design study's written scenes when
    its results exist (the report then has a design section, so the plan includes them)."""
    from analysis import paths
    from analysis.studies.design import space as design
    if not (paths.design_dir(REPO / "results") / "design.json").is_file():
        return N_SCENES
    return N_SCENES + sum(map(len, design.written_names(design.load_config()).values()))
STUDY = yaml.safe_load((REPO / "inputs/studies/accuracy.yaml").read_text())


def _job_count(output: str, rule: str) -> int:
    for line in output.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[0] == rule:
            return int(parts[1])
    raise AssertionError(f"rule {rule} not in the plan:\n{output}")


def _planned_rules(output: str) -> set[str]:
    rules = set()
    for line in output.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit() and parts[0] not in ("total", "job"):
            rules.add(parts[0])
    return rules


def test_dry_run_plans_every_scene():
    result = snakemake("-n", "--forceall", "--quiet", "rules")
    assert result.returncode == 0, result.stderr
    out = result.stdout + result.stderr
    for rule in ("reference_run", "lammps_run"):  # reference_run: and its twin; lammps_run:
        # then the comparison and the figures
        assert _job_count(out, rule) == _runs_planned()
    assert _job_count(out, "accuracy_scene") == len(STUDY["scenes"])
    assert _job_count(out, "accuracy") == 1
    assert _job_count(out, "disagreements") == 1  # one job for the four studies
    assert _job_count(out, "report") == 1
    assert _job_count(out, "summary_figures") == 3  # soft_energy, wall_forces, dissipation


def test_lint_is_clean():
    result = snakemake("--lint")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Congratulations" in result.stdout + result.stderr


def test_slurm_profile_dry_run():
    result = snakemake("-n", "--forceall", "--quiet", "rules", "--profile", "profiles/slurm")
    assert result.returncode == 0, result.stderr
    assert _job_count(result.stdout + result.stderr, "lammps_run") == _runs_planned()


def _workspace(tmp_path, pipeline_config, scenes):
    """A pipeline workspace with its own copy of the code (so a test may touch it) and its
    own inputs; commands run with PYTHONPATH on it."""
    for name in ("analysis", "templates", "benchmarks", "rules"):  # rules/: the Snakefile includes them
        shutil.copytree(REPO / name, tmp_path / name,
                        ignore=shutil.ignore_patterns("__pycache__"))
    (tmp_path / "envs").symlink_to(REPO / "envs")
    (tmp_path / "inputs/scenes").mkdir(parents=True)
    shutil.copytree(REPO / "inputs/schemas", tmp_path / "inputs/schemas")
    shutil.copy(REPO / "inputs/materials.yaml", tmp_path / "inputs")
    shutil.copy(REPO / "Snakefile", tmp_path)
    (tmp_path / "inputs/studies").mkdir()
    shutil.copy(REPO / "inputs/studies/error_model.json", tmp_path / "inputs/studies")
    study = {**STUDY, "scenes": sorted(scenes), **TINY_STUDY}  # the given scenes only
    (tmp_path / "inputs/studies/accuracy.yaml").write_text(yaml.safe_dump(study))
    ensembles = {**yaml.safe_load((REPO / "inputs/studies/ensembles.yaml").read_text()),
                 "realisations": 4, "lammps_realisations": 2}  # seconds, not minutes
    (tmp_path / "inputs/studies/ensembles.yaml").write_text(yaml.safe_dump(ensembles))
    (tmp_path / "inputs/pipeline.yaml").write_text(yaml.safe_dump(pipeline_config))
    for name, data in scenes.items():
        (tmp_path / f"inputs/scenes/{name}.yaml").write_text(yaml.safe_dump(data))
    return tmp_path


TINY = {"name": "tiny", "bead_diameter": 4.76e-3,
        "chain": [{"material": "steel316", "count": 3}, {"material": "ptfe", "count": 2},
                  {"material": "steel316", "count": 2}],
        "striker": {"material": "al2o3", "mass": 0.47e-3, "drop_height": 0.004},
        "wall": {"material": "steel316"}, "gravity": 9.81,
        "sensors": {"top": 2, "soft": 4, "bottom": 7},
        "run": {"duration": 2.0e-4, "timestep": 1.0e-8, "output_interval": 1.0e-6}}


# The tiny workspace's accuracy study: few timesteps and tolerances, so it runs in seconds.
TINY_STUDY = {"timesteps": {"smallest": 1.0e-8, "largest": 1.0e-6},
              "adaptive_tolerances": [1.0e-8],
              "converged": {"tolerance": 1.0e-11, "richardson_timesteps": [2.0e-8, 1.0e-8]},
              "output_intervals": {"timestep": 1.0e-8, "intervals": [1.0e-7, 1.0e-6]}}


def _rule_inputs(work, env) -> dict[str, tuple[str, set[str]]]:
    """rule -> (its shell command, its input files), from snakemake --detailed-summary."""
    summary = snakemake("--detailed-summary", cwd=work, env=env)
    assert summary.returncode == 0, summary.stderr
    lines = summary.stdout.strip().splitlines()
    header = lines[0].split("\t")
    rules = {}
    for line in lines[1:]:
        row = dict(zip(header, line.split("\t"), strict=False))
        rules[row["rule"]] = (row["shellcmd"], set(row["input-file(s)"].split(",")))
    return rules


@pytest.mark.slow
@pytest.mark.lammps
def test_tiny_end_to_end_run_with_derived_code_inputs(tmp_path):
    work = _workspace(tmp_path / "work", {"scenes": ["tiny"], "cost_sizes": [32]}, {"tiny": TINY})
    for name in ("uniform_steel_solitary", "double_container_precompressed_solitary"):
        shutil.copy(REPO / f"inputs/scenes/{name}.yaml", work / "inputs/scenes")  # the benchmark's
    record = tmp_path / "imports"
    env = {"PYTHONPATH": str(work), RECORD_MODULES: str(record)}
    first = snakemake("--cores", "2", cwd=work, env=env)
    assert first.returncode == 0, first.stderr[-3000:]
    comparison = json.loads((work / "results/tiny/comparison.json").read_text())
    assert comparison["wall_peak_agrees"] and not comparison["chaotic"]
    report = (work / "results/report.md").read_text()
    assert "| tiny |" in report and "figures/forces.png" in report
    for figure in ("forces", "space_time"):  # PNG only (figures.SCENE_FORMATS)
        assert (work / f"results/tiny/figures/{figure}.png").stat().st_size > 1000

    # Every module a step imported on this real run is among its rule's inputs.
    rules = _rule_inputs(work, env)
    steps_seen = set()
    for path in record.glob("*.json"):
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
    assert {"reference_run", "lammps_run", "accuracy_scene", "accuracy", "report"} <= steps_seen
    rows = (work / "results/accuracy/accuracy.csv").read_text()
    assert rows.count("\ntiny,") >= 8  # the sweeps ran (3 methods, tolerance, intervals)

    again = snakemake("--cores", "2", cwd=work, env=env)
    assert again.returncode == 0 and "Nothing to be done" in again.stdout + again.stderr

    # Editing the dump reader replans the LAMMPS run and what follows it, not the reference
    # runs. (An edit, not a touch: Snakemake skips inputs whose mtime changed but checksum
    # did not.)
    dumps = work / "analysis/engines/lammps/dumps.py"
    dumps.write_text(dumps.read_text() + "# edited\n")
    plan = snakemake("-n", "--quiet", "rules", cwd=work, env=env)
    assert plan.returncode == 0, plan.stderr
    planned = _planned_rules(plan.stdout + plan.stderr)
    assert {"lammps_run", "accuracy_scene", "report"} <= planned
    assert "reference_run" not in planned


@pytest.mark.parametrize("config,words", [({"scenes": ["nope"]}, "unknown scene(s) nope"),
                                          ({"scenes": "all", "extra": 1}, "extra")])
def test_bad_pipeline_config_is_a_clear_error(tmp_path, config, words):
    work = _workspace(tmp_path, config, {"tiny": TINY})
    result = snakemake("-n", cwd=work, env={"PYTHONPATH": str(work)})
    assert result.returncode != 0
    assert words in result.stdout + result.stderr
    assert not (work / "results").exists()


def test_a_scene_with_an_unknown_figure_is_named_in_one_line_and_left_out(tmp_path):
    work = _workspace(tmp_path, {"scenes": "all"},
                      {"tiny": TINY, "bad": {**TINY, "name": "bad", "figures": ["wall_force"]}})
    result = snakemake("-n", "--quiet", "rules", cwd=work, env={"PYTHONPATH": str(work)})
    assert result.returncode == 0, result.stderr
    out = result.stdout + result.stderr
    assert ("error: inputs/scenes/bad.yaml: figures[0]: 'wall_force' is not one of" in out
            and out.count("; this scene is not run") == 1)
    assert _job_count(out, "reference_run") == 1  # tiny's
    assert not (work / "results").exists()


def test_a_scene_file_with_a_bad_value_is_named_and_the_others_still_plan(tmp_path):
    """With --keep-going the other scenes' runs complete: the Snakefile leaves the bad scene
    out of SCENES instead of stopping at parse time."""
    bad = {**TINY, "name": "bad", "chain": [{**TINY["chain"][0], "mass": -1}, *TINY["chain"][1:]]}
    work = _workspace(tmp_path, {"scenes": "all"}, {"tiny": TINY, "bad": bad})
    result = snakemake("-n", "--keep-going", "--quiet", "rules", cwd=work,
                       env={"PYTHONPATH": str(work)})
    assert result.returncode == 0, result.stderr
    out = result.stdout + result.stderr
    [line] = [ln for ln in out.splitlines() if ln.startswith("error: ")]
    assert line.startswith("error: inputs/scenes/bad.yaml: chain[0].mass: ") and "; fix: " in line
    assert line.endswith("; this scene is not run"), line
    assert _job_count(out, "reference_run") == 1 and _job_count(out, "lammps_run") == 1  # tiny


def test_a_scene_joins_a_figure_across_scenes_by_its_own_figures_key(tmp_path):
    work = _workspace(tmp_path, {"scenes": "all"}, {"tiny": {**TINY, "figures": ["wall_forces"]}})
    result = snakemake("-n", "--quiet", "rules", cwd=work, env={"PYTHONPATH": str(work)})
    assert result.returncode == 0, result.stderr
    assert _job_count(result.stdout + result.stderr, "summary_figures") == 1  # wall_forces


def test_a_scene_file_with_a_bad_name_is_reported_and_the_others_still_plan(tmp_path):
    work = _workspace(tmp_path, {"scenes": "all"}, {"tiny": TINY})
    (work / "inputs/scenes/my scene.yaml").write_text(yaml.safe_dump({**TINY, "name": "my scene"}))
    result = snakemake("-n", "--quiet", "rules", cwd=work, env={"PYTHONPATH": str(work)})
    assert result.returncode == 0, result.stderr
    out = result.stdout + result.stderr
    assert "inputs/scenes/my scene.yaml" in out and "rename the file" in out
    assert _job_count(out, "reference_run") == 1  # tiny still runs


@pytest.mark.slow
@pytest.mark.lammps
def test_the_design_study_runs_through_the_pipeline_in_both_engines(tmp_path):
    """`snakemake design` on the tiny study of tests/test_design.py: its jobs, the merge, the
    written scenes run by the normal rules in both engines, the ensembles and the verdict."""
    from tests.test_design import TINY as DESIGN
    names = ["double_container_solitary", "uniform_steel_solitary", "double_container_shock"]
    scenes = {n: yaml.safe_load((REPO / f"inputs/scenes/{n}.yaml").read_text()) for n in names}
    work = _workspace(tmp_path, {"scenes": names, "design_study": "inputs/studies/design.yaml"},
                      scenes)
    (work / "inputs/studies/design.yaml").write_text(yaml.safe_dump(DESIGN))
    env = {"PYTHONPATH": str(work)}
    done = snakemake("--cores", "2", "design", cwd=work, env=env)
    assert done.returncode == 0, done.stderr[-3000:]
    record = json.loads((work / "results/design/design.json").read_text())
    rows = (work / "results/design/ranking.csv").read_text().strip().splitlines()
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
    assert (work / "results/design/space_time.png").stat().st_size > 200_000
    plan = snakemake("-n", "design", cwd=work, env=env)
    assert plan.returncode == 0 and "Nothing to be done" in plan.stdout + plan.stderr
