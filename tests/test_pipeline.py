"""Tier 4: the Snakemake pipeline: dry runs, lint, the SLURM profile, a tiny end-to-end run."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from analysis.inputs import REPO

BIN = Path(sys.executable).parent
SNAKEMAKE = str(BIN / "snakemake")
N_SCENES = len(list((REPO / "inputs/scenes").glob("*.yaml")))


def snakemake(*args, cwd=REPO):
    env = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}",
           "PYTHONPATH": str(REPO)}
    return subprocess.run([SNAKEMAKE, *args], cwd=cwd, env=env, capture_output=True, text=True)


def _job_count(output: str, rule: str) -> int:
    for line in output.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[0] == rule:
            return int(parts[1])
    raise AssertionError(f"rule {rule} not in the plan:\n{output}")


def test_dry_run_plans_every_scene():
    result = snakemake("-n", "--forceall", "--quiet", "rules")
    assert result.returncode == 0, result.stderr
    out = result.stdout + result.stderr
    for rule in ("integrate_reference", "integrate_perturbed", "render_lammps", "run_lammps",
                 "parse_lammps", "compare", "scene_figures"):
        assert _job_count(out, rule) == N_SCENES
    assert _job_count(out, "signals") == 3 * N_SCENES  # reference, perturbed, lammps
    assert _job_count(out, "report") == 1 and _job_count(out, "summary_figures") == 1


def test_lint_is_clean():
    result = snakemake("--lint")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Congratulations" in result.stdout + result.stderr


def test_slurm_profile_dry_run():
    result = snakemake("-n", "--forceall", "--quiet", "rules", "--profile", "profiles/slurm")
    assert result.returncode == 0, result.stderr
    assert _job_count(result.stdout + result.stderr, "run_lammps") == N_SCENES


def _workspace(tmp_path, pipeline_config, scenes):
    """A pipeline workspace: the repository's code and templates, its own inputs."""
    for name in ("analysis", "templates", "envs"):
        (tmp_path / name).symlink_to(REPO / name)
    (tmp_path / "inputs/scenes").mkdir(parents=True)
    shutil.copytree(REPO / "inputs/schemas", tmp_path / "inputs/schemas")
    shutil.copy(REPO / "inputs/materials.yaml", tmp_path / "inputs")
    shutil.copy(REPO / "Snakefile", tmp_path)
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


def test_tiny_end_to_end_run_and_rerun_does_nothing(tmp_path):
    work = _workspace(tmp_path, {"scenes": "all"}, {"tiny": TINY})
    first = snakemake("--cores", "2", cwd=work)
    assert first.returncode == 0, first.stderr[-3000:]
    comparison = json.loads((work / "results/tiny/comparison.json").read_text())
    assert comparison["wall_peak_agrees"] and not comparison["chaotic"]
    report = (work / "results/report.md").read_text()
    assert "| tiny |" in report and "figures/forces.png" in report
    for figure in ("forces", "space_time"):
        for ext in ("png", "pdf"):
            assert (work / f"results/tiny/figures/{figure}.{ext}").stat().st_size > 1000
    again = snakemake("--cores", "2", cwd=work)
    assert again.returncode == 0 and "Nothing to be done" in again.stdout + again.stderr


@pytest.mark.parametrize("config,words", [({"scenes": ["nope"]}, "unknown scene(s) nope"),
                                          ({"scenes": "all", "extra": 1}, "extra")])
def test_bad_pipeline_config_is_a_clear_error(tmp_path, config, words):
    work = _workspace(tmp_path, config, {"tiny": TINY})
    result = snakemake("-n", cwd=work)
    assert result.returncode != 0
    assert words in result.stdout + result.stderr
    assert not (work / "results").exists()
