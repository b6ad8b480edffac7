"""Pipeline workspaces, and the session's one pipeline run in one of them.

A workspace is a folder with its own copy of the code and small inputs (workspace()). The
pipeline run (tests/integration/test_pipeline.py reads it) is one process of its own,
`python -m tests.integration.pipeline_run ROOT`, on ROOT/work: the targets `design` (the tiny
design study) and `all` (the default, on the tiny scene) but the report, in one invocation so
that their jobs share the cores; then the default target, which is then the report alone,
with the design section (the report rule reads the design study's record only when it exists
as the Snakefile is read); then both targets once more; then the dump reader edited and
`--detailed-summary` read. It writes each command's exit status and output to
ROOT/runs.json.

tests/conftest.py starts it at the session's first test when the session holds a test that
reads it, so that its jobs run beside the tests before that one: they are single-threaded
(one core of two) while the run's jobs keep both busy. Started then, it is also started
before tests/unit/'s guard, whose processes it is not."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import yaml

from analysis.paths import RECORD_MODULES, REPO
from tests.helpers import TINY_DESIGN, snakemake

STUDY = yaml.safe_load((REPO / "inputs/studies/accuracy.yaml").read_text())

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


def workspace(folder: Path, pipeline_config, scenes) -> Path:
    """A pipeline workspace with its own copy of the code (so a test may touch it) and its
    own inputs; commands run with PYTHONPATH on it. The Snakefile comes with its rules/ (when
    it has them). The code's __pycache__ folders come too: numba's compiled kernels and the
    byte code hold the stamps (mtime, size) of the sources, which the copy keeps, so no step
    compiles them again; a source a test edits is compiled anew."""
    for name in ("analysis", "templates", "benchmarks", "rules"):
        if (REPO / name).is_dir():
            shutil.copytree(REPO / name, folder / name)
    (folder / "envs").symlink_to(REPO / "envs")
    (folder / "inputs/scenes").mkdir(parents=True)
    shutil.copytree(REPO / "inputs/schemas", folder / "inputs/schemas")
    shutil.copy(REPO / "inputs/materials.yaml", folder / "inputs")
    shutil.copy(REPO / "Snakefile", folder)
    (folder / "inputs/studies").mkdir()
    shutil.copy(REPO / "inputs/studies/error_model.json", folder / "inputs/studies")
    study = {**STUDY, "scenes": sorted(scenes), **TINY_STUDY}  # the given scenes only
    (folder / "inputs/studies/accuracy.yaml").write_text(yaml.safe_dump(study))
    ensembles = {**yaml.safe_load((REPO / "inputs/studies/ensembles.yaml").read_text()),
                 "realisations": 4, "lammps_realisations": 2}  # seconds, not minutes
    (folder / "inputs/studies/ensembles.yaml").write_text(yaml.safe_dump(ensembles))
    (folder / "inputs/pipeline.yaml").write_text(yaml.safe_dump(pipeline_config))
    for name, data in scenes.items():
        (folder / f"inputs/scenes/{name}.yaml").write_text(yaml.safe_dump(data))
    return folder


# The tiny design study in fewer jobs: one exhaustive batch and one annealing start per loading
# (tests/unit/test_design.py splits the space into batches and anneals from several starts);
# the merge, the written scenes (its five best and two yardsticks per loading, the least the
# schema allows), their ensembles and the verdict are the same.
PIPELINE_DESIGN = {**TINY_DESIGN, "loadings": {
    name: {**loading, "exhaustive": {**loading["exhaustive"], "batch": 1000},
           "annealing": {**loading["annealing"], "starts": 1}}
    for name, loading in TINY_DESIGN["loadings"].items()}}
# The scenes the design study starts from (base scenes and yardsticks), and benchmarks/scale.py's.
PAPER_SCENES = ("double_container_solitary", "double_container_shock", "uniform_steel_solitary",
                "double_container_precompressed_solitary")
BENCHMARK_CHAIN = "double_container_precompressed_solitary"  # its paper chain, run for 0.2 ms here
EDITED = "analysis/engines/lammps/dumps.py"  # the dump reader, edited before the summary
# Snakemake's greedy scheduler starts the next job as one ends; its default (ilp) first solves
# an integer programme in a CBC process, 46 times in this run, while a core waits. The jobs
# and their outputs are the same: only their order differs.
SCHEDULER = ("--scheduler", "greedy")


def build(root: Path) -> None:
    """The run's workspace, root/work."""
    work = workspace(root / "work", {"scenes": ["tiny"], "cost_sizes": [32],
                                     "design_study": "inputs/studies/design.yaml"},
                     {"tiny": TINY})
    for name in PAPER_SCENES:
        scene = yaml.safe_load((REPO / f"inputs/scenes/{name}.yaml").read_text())
        if name == BENCHMARK_CHAIN:
            scene["run"]["duration"] = 2.0e-4  # its 2 ms are 160 000 steps in each engine
        (work / f"inputs/scenes/{name}.yaml").write_text(yaml.safe_dump(scene))
    (work / "inputs/studies/design.yaml").write_text(yaml.safe_dump(PIPELINE_DESIGN))


def _env(root: Path) -> dict:
    """The steps' environment. One numba thread each: Snakemake counts a core per job, and
    the jobs that run batches (design_job, design_ensemble, ensembles) would each start a
    thread per core beside the other job and the tests (the batches are the same to the bit
    on any number of threads: tests/unit/test_batch.py)."""
    return {"PYTHONPATH": str(root / "work"), RECORD_MODULES: str(root / "imports"),
            "NUMBA_NUM_THREADS": "1"}


def main(root: Path) -> None:
    """Run the commands on root/work, each while the one before succeeded; write runs.json."""
    work, runs = root / "work", []

    def run(*args):
        start = time.perf_counter()
        done = snakemake(*args, *SCHEDULER, cwd=work, env=_env(root))
        runs.append({"args": list(args), "returncode": done.returncode, "stdout": done.stdout,
                     "stderr": done.stderr, "seconds": time.perf_counter() - start})
        return done.returncode == 0

    if (run("--cores", "2", "all", "design", "--omit-from", "report") and run("--cores", "2")
            and run("--cores", "2", "all", "design")):
        # an edit, not a touch: Snakemake skips inputs whose mtime changed but checksum did not
        edited = work / EDITED
        edited.write_text(edited.read_text() + "# edited\n")
        run("--detailed-summary", "all", "design")
    (root / "runs.tmp").write_text(json.dumps(runs))
    (root / "runs.tmp").replace(root / "runs.json")


@dataclass
class PipelineRun:
    work: Path  # the workspace
    imports: Path  # each step's imported modules (RECORD_MODULES), one file per process
    again: subprocess.CompletedProcess  # both targets run once more
    summary: list[dict]  # --detailed-summary's rows after the edit of the dump reader


def _rows(summary: str) -> list[dict]:
    """--detailed-summary's table: a row per output (its rule, the input files and shell
    command recorded when it was made, and whether the plan updates it)."""
    lines = summary.strip().splitlines()
    header = lines[0].split("\t")
    return [dict(zip(header, line.split("\t"), strict=False)) for line in lines[1:]]


class Background:
    """The run's process, started on a new workspace under root."""

    def __init__(self, root: Path):
        self.root = root
        build(root)
        self.log = (root / "driver.log").open("w")
        self.process = subprocess.Popen(
            [sys.executable, "-m", "tests.integration.pipeline_run", str(root)], cwd=REPO,
            stdout=self.log, stderr=subprocess.STDOUT, start_new_session=True)

    def result(self) -> PipelineRun:
        """The run, once its process has ended; each command must have succeeded."""
        self.process.wait()
        assert self.process.returncode == 0, (self.root / "driver.log").read_text()[-3000:]
        runs = json.loads((self.root / "runs.json").read_text())
        for run in runs:
            assert run["returncode"] == 0, f"snakemake {' '.join(run['args'])}:\n{run['stderr'][-3000:]}"
        assert len(runs) == 4, runs
        again = subprocess.CompletedProcess(runs[2]["args"], 0, runs[2]["stdout"], runs[2]["stderr"])
        return PipelineRun(self.root / "work", self.root / "imports", again, _rows(runs[3]["stdout"]))

    def stop(self) -> None:
        """End the run if it is still going (the session ended first), jobs and all."""
        if self.process.poll() is None:
            os.killpg(self.process.pid, signal.SIGTERM)
            try:
                self.process.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(self.process.pid, signal.SIGKILL)
                self.process.wait()
        self.log.close()


if __name__ == "__main__":
    main(Path(sys.argv[1]))
