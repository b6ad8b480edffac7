"""Benchmark: the default pipeline from nothing, in fresh clones of this repository.

For each commit given (default: HEAD), in the order given: `git clone` into a scratch folder,
`make .venv/.installed` with empty package caches of its own (UV_CACHE_DIR and PIP_CACHE_DIR
in the scratch folder: the user's caches are not touched), then `make reproduce`, each timed,
with SLURM's programs kept off PATH (benchmarks/dry_run.py: Snakemake's SLURM plugin waits 9 s
at every start for a controller that is installed but not running). Prints a row per run:
the set-up, the pipeline, both, the pipeline's span (benchmarks/pipeline.py, from the run's
Snakemake benchmark files: "-" for code without them) and the cost study's LAMMPS step on the
paper chain without dumps (the same input in every run: it measures the machine).

A run takes 4-8 min on a 2-core machine, whose speed drifts by 10-25 % from run to run: give
the commits to compare in turns (before, after, before, after).
Run: .venv/bin/python benchmarks/fresh_clone.py [COMMIT ...] [--keep DIR]"""

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from dry_run import REPO, path_without_slurm  # noqa: E402
from pipeline import jobs, span_s  # noqa: E402

STEP = re.compile(r"^\s+no (?:dumps|output)\b.*?([\d.]+) us\s+\d+x$", re.MULTILINE)


def timed(command: list[str], folder: Path, env: dict, log: Path) -> float:
    """Seconds `command` took in folder; exits with its log's last lines if it failed."""
    start = time.perf_counter()
    with log.open("w") as out:
        done = subprocess.run(command, cwd=folder, env=env, stdout=out, stderr=subprocess.STDOUT)
    if done.returncode != 0:
        sys.exit(f"error: {' '.join(command)} failed in {folder} (exit {done.returncode}); "
                 f"its log, {log}, ends:\n" + "\n".join(log.read_text().splitlines()[-20:]))
    return time.perf_counter() - start


def lammps_step(results: Path) -> str:
    log = results / "logs" / "cost_scaling.log"
    found = STEP.search(log.read_text()) if log.is_file() else None
    return f"{found.group(1)} us" if found else "-"


def span(results: Path) -> str:
    try:
        return f"{span_s(jobs(results)):.0f} s"
    except SystemExit:  # code from before the rules' benchmark files
        return "-"


def fresh_run(commit: str, scratch: Path) -> str:
    """One run from nothing in scratch; its table row."""
    clone = scratch / "clone"
    subprocess.run(["git", "clone", "--quiet", str(REPO), str(clone)], check=True)
    subprocess.run(["git", "checkout", "--quiet", commit], cwd=clone, check=True)
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=clone, check=True,
                            capture_output=True, text=True).stdout.strip()
    env = {**os.environ, "PATH": path_without_slurm(scratch, interpreter=False),
           "UV_CACHE_DIR": str(scratch / "uv-cache"), "PIP_CACHE_DIR": str(scratch / "pip-cache")}
    env.pop("VIRTUAL_ENV", None)
    setup = timed(["make", ".venv/.installed"], clone, env, scratch / "setup.log")
    pipeline = timed(["make", "reproduce"], clone, env, scratch / "reproduce.log")
    results = clone / "results"
    return (f"| {commit} | {setup:.0f} s | {pipeline:.0f} s | {setup + pipeline:.0f} s | "
            f"{span(results)} | {lammps_step(results)} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("commits", nargs="*", default=["HEAD"])
    parser.add_argument("--keep", type=Path, help="keep each run's clone and logs in DIR/<n>")
    args = parser.parse_args()
    for commit in args.commits:  # all checked before the first run's minutes
        if subprocess.run(["git", "rev-parse", "--verify", "--quiet", f"{commit}^{{commit}}"],
                          cwd=REPO, capture_output=True).returncode != 0:
            sys.exit(f"error: {commit}: not a commit of {REPO}; fix: give a commit, branch or "
                     "tag of this repository")
    print("| commit | `.venv/` | `make reproduce` | all | pipeline span | LAMMPS step |")
    print("|---|---:|---:|---:|---:|---:|", flush=True)
    for n, commit in enumerate(args.commits, start=1):
        if args.keep:
            scratch = args.keep.resolve() / str(n)
            if scratch.exists():
                sys.exit(f"error: {scratch} exists; fix: give --keep an empty folder")
            scratch.mkdir(parents=True)
            print(fresh_run(commit, scratch), flush=True)
        else:
            with tempfile.TemporaryDirectory(prefix="fresh-clone-") as scratch:
                print(fresh_run(commit, Path(scratch)), flush=True)


if __name__ == "__main__":
    try:
        main()
    except KeyboardInterrupt:  # make and its jobs, in this process group, end with it
        sys.exit("interrupted")
