"""Benchmark: where the pipeline's time goes, per rule, from Snakemake's own measurements.

Every rule of the pipeline has a `benchmark:` file (analysis.paths.benchmark,
results/benchmarks/<rule>/<job>.tsv), which Snakemake writes when the job ends: its wall
seconds, its CPU seconds and its peak resident memory. This prints, per rule, the jobs, their
wall and CPU seconds (total and longest job) and the largest peak memory, and the pipeline's
span: from the first job's start (a file's time less its wall seconds) to the last job's end.
Snakemake samples a job's process tree (every 0.5 s for its first 30 samples, then every
30 s), so its CPU seconds miss processes that start and end between two samples: for steps
that start short-lived processes (the LAMMPS runs of the ensembles and of the accuracy study)
they are a lower bound, and the wall seconds are the figure to read.
A step run in the warm interpreter (analysis.warm) is a child of its server, not of
the job, so Snakemake samples only the job's client. For those rules the CPU seconds and peak
memory come from the server's log (results/logs/warm.log): the kernel's accounting of each
step and of the processes it waited for (lmp included), exact, and its peak resident memory
with the server's preloaded modules (~200 MB) in it; they are used when the log holds as many
finished steps of the rule as it has benchmark files (one Snakemake invocation), else the
sampled figures are kept, marked.
It also sums LAMMPS' own loop time over the runs the steps' logs report (runner.loop_times),
per step. With --doc it also writes the table into the marked block of that Markdown file
(docs/performance.md), so that the doc's figures are those of a run, not typed in.

Run: .venv/bin/python benchmarks/pipeline.py [--results results] [--doc docs/performance.md]"""

import argparse
import re
import sys
from datetime import datetime
from pathlib import Path

import pandas as pd

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from analysis import paths, runner, warm  # noqa: E402

BEGIN, END = "<!-- pipeline-benchmark:begin -->", "<!-- pipeline-benchmark:end -->"


def jobs(results: Path) -> pd.DataFrame:
    """One row per job: rule, job, wall s, CPU s, peak RSS (MB), and its end (a timestamp)."""
    rows = []
    for tsv in sorted(paths.benchmarks_dir(results).glob("*/*.tsv")):
        table = pd.read_csv(tsv, sep="\t")
        if table.empty:
            continue
        last = table.iloc[-1]  # Snakemake appends one row per repeat: 1 here
        rows.append({"rule": tsv.parent.name, "job": tsv.stem, "wall_s": float(last["s"]),
                     "cpu_s": float(last["cpu_time"]), "max_rss_mb": float(last["max_rss"]),
                     "end": tsv.stat().st_mtime})
    if not rows:
        sys.exit(f"error: {paths.benchmarks_dir(results)}: no benchmark files; fix: run the "
                 "pipeline first (make reproduce)")
    return pd.DataFrame(rows)


def warm_steps(results: Path) -> pd.DataFrame:
    """One row per step the warm interpreter ran (its log): rule, CPU s, peak RSS (MB)."""
    log = paths.log(results, "warm")
    rows = [{"rule": step.replace("-", "_"), "cpu_s": cpu, "max_rss_mb": peak}
            for step, cpu, peak in (warm.finished_steps(log) if log.is_file() else [])]
    return pd.DataFrame(rows, columns=["rule", "cpu_s", "max_rss_mb"])


def per_rule(table: pd.DataFrame, warm: pd.DataFrame) -> pd.DataFrame:
    """Per rule: jobs, wall (sum, longest), CPU (sum), peak memory, and where the last two
    come from ("warm": the warm interpreter's log; "sampled": Snakemake's)."""
    grouped = table.groupby("rule")
    out = pd.DataFrame({"jobs": grouped.size(), "wall_s": grouped["wall_s"].sum(),
                        "longest_s": grouped["wall_s"].max(), "cpu_s": grouped["cpu_s"].sum(),
                        "max_rss_mb": grouped["max_rss_mb"].max(), "source": "sampled"})
    for rule, steps in warm.groupby("rule"):
        if rule in out.index and len(steps) == out.at[rule, "jobs"]:
            out.loc[rule, ["cpu_s", "max_rss_mb", "source"]] = (
                steps["cpu_s"].sum(), steps["max_rss_mb"].max(), "warm")
    return out.sort_values("wall_s", ascending=False)


def lammps_loops(results: Path) -> dict[str, tuple[int, float]]:
    """LAMMPS' own loop time in the steps' logs (runner.loop_times), per log name (the step,
    e.g. ensembles, accuracy_scene, lammps): runs and seconds."""
    found: dict[str, tuple[int, float]] = {}
    for log in sorted((Path(results) / "logs").rglob("*.log")):
        times = runner.loop_times(log.read_text(errors="replace"))
        if times:
            runs, seconds = found.get(log.stem, (0, 0.0))
            found[log.stem] = (runs + len(times), seconds + sum(times))
    return dict(sorted(found.items(), key=lambda item: -item[1][1]))


def span_s(table: pd.DataFrame) -> float:
    """From the first job's start to the last job's end (s)."""
    return float(table["end"].max() - (table["end"] - table["wall_s"]).min())


def markdown(rules: pd.DataFrame, table: pd.DataFrame, loops: dict) -> str:
    lines = ["| rule | jobs | wall s (sum) | longest job s | CPU s (sum) | peak memory MB |",
             "|---|---:|---:|---:|---:|---:|"]
    for rule, r in rules.iterrows():
        mark = "" if r.source == "warm" else "*"
        lines.append(f"| {rule} | {int(r.jobs)} | {r.wall_s:.1f} | {r.longest_s:.1f} | "
                     f"{r.cpu_s:.1f}{mark} | {r.max_rss_mb:.0f}{mark} |")
    total = rules.sum(numeric_only=True)
    ended = datetime.fromtimestamp(table["end"].max()).strftime("%Y-%m-%d %H:%M")
    lines.append(f"| all | {int(total.jobs)} | {total.wall_s:.1f} | | {total.cpu_s:.1f} | |")
    lines.append("")
    if (rules.source == "sampled").any():
        lines.append("\\* Snakemake's sampled CPU seconds (a lower bound: processes that start "
                     "and end between two samples are missed) and peak memory; the others are "
                     "the warm interpreter's exact accounting of each step (results/logs/warm.log).")
        lines.append("")
    lines.append(f"The pipeline's span, first job's start to last job's end: "
                 f"{span_s(table):.0f} s (run ending {ended}).")
    if loops:
        runs = sum(n for n, _ in loops.values())
        seconds = sum(s for _, s in loops.values())
        parts = ", ".join(f"{name} {n} run{'s' * (n != 1)} {s:.0f} s"
                          for name, (n, s) in loops.items())
        lines.append(f"Of its CPU seconds, LAMMPS' own integration loop (its 'Loop time', as "
                     f"the steps' logs report it; the cost benchmark's runs not counted): "
                     f"{runs} runs, {seconds:.0f} s ({parts}).")
    return "\n".join(lines)


def write_doc(doc: Path, block: str) -> None:
    if not doc.is_file():
        sys.exit(f"error: {doc}: no such file; fix: give the Markdown file that holds the table "
                 "(docs/performance.md)")
    text = doc.read_text()
    pattern = re.compile(rf"{re.escape(BEGIN)}.*?{re.escape(END)}", re.DOTALL)
    if not pattern.search(text):
        sys.exit(f"error: {doc}: no {BEGIN} ... {END} block; fix: add the two markers where "
                 "the table goes")
    doc.write_text(pattern.sub(lambda _: f"{BEGIN}\n{block}\n{END}", text))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--results", type=Path, default=REPO / "results")
    parser.add_argument("--doc", type=Path, help="write the table into this Markdown file's "
                        "marked block")
    args = parser.parse_args()
    table = jobs(args.results)
    block = markdown(per_rule(table, warm_steps(args.results)), table, lammps_loops(args.results))
    print(block)
    if args.doc:
        write_doc(args.doc, block)
        print(f"wrote the table into {args.doc}")


if __name__ == "__main__":
    main()
