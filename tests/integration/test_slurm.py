"""The pipeline on SLURM (marker slurm, `make test-slurm`; deselected by default).
One paper scene's runs go through the cluster profile (profiles/slurm, then profiles/slurm-local)
on the one-node SLURM of scripts/slurm-local.sh, and must give the same numbers as a local
`snakemake --cores 2` run of the same targets. The profile checks at the end need no SLURM."""

import json
import re
import shutil
import subprocess
from dataclasses import fields

import numpy as np
import pytest
import yaml

from analysis import paths
from analysis.engines.trajectory import Trajectory
from analysis.paths import REPO
from tests.helpers import snakemake

SCRIPT = REPO / "scripts/slurm-local.sh"
PROFILES = ["--profile", "profiles/slurm", "--profile", "profiles/slurm-local"]
SCENE = "uniform_steel_solitary"
R = "results"
# The targets run both ways: one list, a paper scene's runs and two batches of the design
# search (rule design_job, 700 candidates each).
TARGETS = [
    str(paths.trajectory(R, SCENE, "reference")),
    str(paths.summary(R, SCENE, "reference")),
    str(paths.summary(R, SCENE, "perturbed")),
    str(paths.signals(R, SCENE, "perturbed")),
    str(paths.trajectory(R, SCENE, "lammps")),
    str(paths.summary(R, SCENE, "lammps")),
    str(paths.comparison(R, SCENE)),
    str(paths.design_part(R, "solitary", "000")),
    str(paths.design_part(R, "solitary", "001")),
]
# The profile groups the scene's two runs into one job (group `small`) and the two design
# batches into another (group `design`, up to 4 per job): two SLURM allocations, side by side.
ALLOCATIONS = 2
# A hung run (the plugin losing its jobs' states) never ends; the targets take 40-80 s on
# SLURM here (10-25 s locally), so 300 s is a hang, not a slow machine.
TIMEOUT_S = 300
# Fields (of summary.json, comparison.json, Trajectory) that differ between any two runs of the
# same numbers: the wall-clock times (a design job's kernel_s too), and the provenance (the
# date, the command's absolute path).
# what differs between two runs of the same code: timings (at any depth of a record) and
# the provenance (dates, command lines)
VOLATILE = {"wall_clock_s", "kernel_s", "evaluate_s", "jobs_wall_clock_s", "candidates_per_s",
            "provenance"}


def _running() -> bool:
    return subprocess.run([SCRIPT, "status"], capture_output=True).returncode == 0


@pytest.fixture(scope="module")
def slurm_cluster():
    """The local SLURM: started with the script if it is not running, stopped if started here."""
    started = not _running()
    if started:
        result = subprocess.run([SCRIPT, "start"], capture_output=True, text=True)
        assert result.returncode == 0, f"{SCRIPT} start failed:\n{result.stdout}{result.stderr}"
    yield
    if started:
        result = subprocess.run([SCRIPT, "stop"], capture_output=True, text=True)
        assert result.returncode == 0, f"{SCRIPT} stop failed:\n{result.stdout}{result.stderr}"


def _workspace(folder):
    """A copy of the checkout without its results, so a run does not touch results/."""
    shutil.copytree(REPO, folder, symlinks=True, ignore=shutil.ignore_patterns(
        ".git", ".venv", "results", ".snakemake", "__pycache__", ".pytest_cache", ".ruff_cache"))
    return folder


def _run(work, *args):
    """snakemake on TARGETS in work, only SCENE selected (the pipeline config's override)."""
    result = snakemake(*args, *TARGETS, "--config", f"scenes=[{SCENE}]", cwd=work,
                       env={"PYTHONPATH": str(work)}, timeout=TIMEOUT_S)
    assert result.returncode == 0, result.stdout + result.stderr
    return result.stdout + result.stderr


def _same_json(a, b, where):
    if isinstance(a, dict):
        assert isinstance(b, dict) and set(a) == set(b), where
        for key in set(a) - VOLATILE:
            _same_json(a[key], b[key], f"{where}.{key}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _same_json(x, y, f"{where}[{i}]")
    else:  # the same code on the same machine: the same doubles, exactly
        assert a == b or (a != a and b != b), f"{where}: {a!r} != {b!r}"


@pytest.mark.slurm
@pytest.mark.pipeline
@pytest.mark.lammps
@pytest.mark.slow
def test_a_scene_through_the_slurm_profile_gives_the_local_numbers(tmp_path, slurm_cluster):
    local = _workspace(tmp_path / "local")
    _run(local, "--cores", "2")
    cluster = _workspace(tmp_path / "slurm")
    log = _run(cluster, *PROFILES)

    # one sbatch per group job (the plugin logs each submission)
    jobs = re.findall(r"has been submitted with SLURM jobid (\d+)", log)
    assert len(jobs) == ALLOCATIONS, log
    for target in TARGETS:
        mine, theirs = local / target, cluster / target
        assert theirs.is_file(), f"{target} missing after the SLURM run"
        if target.endswith(paths.TRAJECTORY):
            a, b = Trajectory.load(mine), Trajectory.load(theirs)
            for field in fields(Trajectory):
                if field.name in VOLATILE:
                    continue
                x, y = getattr(a, field.name), getattr(b, field.name)
                # bit for bit: the same code on the same machine, NaN where NaN
                assert np.array_equal(x, y, equal_nan=field.type is np.ndarray), f"{target}: {field.name}"
        elif target.endswith(".json"):
            a, b = (json.loads(p.read_text()) for p in (mine, theirs))
            _same_json(a, b, target)
        else:  # the twin's signals.csv: text written from the same doubles
            assert mine.read_bytes() == theirs.read_bytes(), target


@pytest.mark.slurm
@pytest.mark.pipeline
def test_a_job_failing_on_slurm_fails_the_run_and_does_not_hang(tmp_path, slurm_cluster):
    work = _workspace(tmp_path / "slurm")
    (work / "analysis/__main__.py").write_text('import sys\nsys.exit("deliberate failure")\n')
    # --retries 0: the profile's one retry would only fail a second time
    result = snakemake(*PROFILES, "--retries", "0", TARGETS[0], "--config", f"scenes=[{SCENE}]",
                       cwd=work, env={"PYTHONPATH": str(work)}, timeout=TIMEOUT_S)
    out = result.stdout + result.stderr
    assert result.returncode != 0, out
    assert "Error in group small" in out and "Error in rule reference_run" in out, out
    assert not (work / TARGETS[0]).exists()


def _profile(name):
    return yaml.safe_load((REPO / f"profiles/{name}/config.yaml").read_text())


def test_the_local_profile_restates_the_cluster_defaults_but_account_and_partition():
    # Snakemake replaces a profile key whole, so profiles/slurm-local repeats default-resources
    cluster, local = _profile("slurm")["default-resources"], _profile("slurm-local")["default-resources"]
    partition = re.search(r"^PARTITION=(\S+)", SCRIPT.read_text(), re.M).group(1)
    assert local["slurm_partition"] == partition  # the one scripts/slurm-local.sh writes
    assert "slurm_account" not in local  # the local cluster has no accounts (no accounting)
    rest = {k: v for k, v in cluster.items() if k not in ("slurm_account", "slurm_partition")}
    assert {k: v for k, v in local.items() if k != "slurm_partition"} == rest


@pytest.mark.pipeline
def test_the_two_profiles_plan_a_scene_and_the_design_batches_as_one_group_job_each():
    result = snakemake("-n", *PROFILES, *TARGETS, "--config", f"scenes=[{SCENE}]", "--forceall")
    assert result.returncode == 0, result.stdout + result.stderr
    out = result.stdout + result.stderr
    assert out.count("Group job small") == 1, out  # the scene's two rules in one job
    assert out.count("Group job design") == 1, out  # both batches in one job
    assert "Using profiles profiles/slurm and profiles/slurm-local" in out
