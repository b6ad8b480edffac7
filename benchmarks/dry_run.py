"""Benchmark: `snakemake -n` on a finished pipeline, against Snakemake's own floor.

Runs `snakemake -n --quiet` in each checkout given (default: this one), whose pipeline
must be finished (nothing to do), and in a scratch folder with a one-rule Snakefile (the
floor: Snakemake's imports and start-up alone), interleaved so that a busy spell of the
machine falls on all of them; prints the minimum and the median of the wall times.

SLURM's `scontrol` is kept off PATH: Snakemake imports its SLURM plugin at every start, and
that plugin runs `scontrol show config`, which waits 9 s for a controller when slurm-wlm is
installed (make test-slurm) but not running; a machine without SLURM has no such wait.
Run: .venv/bin/python benchmarks/dry_run.py [CHECKOUT ...] [--repeats N]"""

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
SLURM_TOOLS = {"scontrol", "sacct", "squeue", "sinfo", "sbatch", "srun", "scancel"}
FLOOR = 'rule all:\n    input: "a"\n\nrule a:\n    output: "a"\n    shell: "touch a"\n'


def path_without_slurm(scratch: Path, interpreter: bool = True) -> str:
    """A PATH of links (in scratch/bin) to every program of PATH but SLURM's, after this
    interpreter's folder unless not interpreter (a fresh clone builds its own)."""
    links = scratch / "bin"
    links.mkdir()
    for folder in os.environ["PATH"].split(os.pathsep):
        for program in Path(folder).glob("*") if Path(folder).is_dir() else ():
            target = links / program.name
            if program.name not in SLURM_TOOLS and not target.exists():
                target.symlink_to(program)
    first = [str(Path(sys.executable).parent)] if interpreter else []
    return os.pathsep.join([*first, str(links)])


def dry_run(folder: Path, path: str) -> float:
    snakemake = shutil.which("snakemake", path=path)
    start = time.perf_counter()
    done = subprocess.run([snakemake, "-n", "--quiet"], cwd=folder, capture_output=True,
                          text=True, env={**os.environ, "PATH": path})
    elapsed = time.perf_counter() - start
    if done.returncode != 0 or "Nothing to be done" not in done.stdout + done.stderr:
        sys.exit(f"error: {folder}: snakemake -n has work to do or failed; fix: finish its "
                 f"pipeline first (make reproduce)\n{done.stderr[-2000:]}")
    return elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("checkouts", nargs="*", type=Path, default=[REPO])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        scratch = Path(scratch)
        path = path_without_slurm(scratch)
        floor = scratch / "floor"
        floor.mkdir()
        (floor / "Snakefile").write_text(FLOOR)
        (floor / "a").touch()
        folders = {"one-rule Snakefile (floor)": floor,
                   **{str(c.resolve()): c.resolve() for c in args.checkouts}}
        times = {name: [] for name in folders}
        for _ in range(args.repeats):
            for name, folder in folders.items():
                times[name].append(dry_run(folder, path))
    print(f"snakemake -n, {args.repeats} runs each (load {os.getloadavg()[0]:.2f}):")
    for name, values in times.items():
        print(f"  min {min(values):5.2f} s  median {statistics.median(values):5.2f} s  {name}")


if __name__ == "__main__":
    main()
