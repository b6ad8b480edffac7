"""Where things are: the one place that knows the project's folders and file names.

Inputs (scenes, materials, schemas, studies) and templates live in the repository's
``inputs/`` and ``templates/``; a wheel carries the same folders inside the package
(``analysis/inputs``, ``analysis/templates``, mapped in by pyproject.toml), and this module
finds them either way. The environment variable GRANULAR_CONTAINERS_INPUTS, if set, names
another inputs folder laid out as ``inputs/`` (materials.yaml, schemas/, scenes/, studies/).
Outputs go under a results root (``results/`` in the pipeline), laid out as

    <root>/<scene>/<run>/trajectory.h5md, signals.csv, summary.json  (perturbed: no trajectory)
    <root>/<scene>/lammps/run/in.lammps, chain.data, log.lammps, atoms.dump, contacts.dump
    <root>/<scene>/comparison.json
    <root>/<scene>/figures/<name>.png|.pdf
    DIR/reference/, DIR/lammps/ (each as simulate writes it), comparison.json, figures/,
        summary.json                               (the run command's folder)
    <root>/figures/<name>.png|.pdf                 (figures across scenes)
    <root>/report.md, <root>/report.rst (the HTML report's landing page), <root>/claims.json
    <root>/report/<section>.html   (the HTML report's page of each section of report.md)
    <root>/logs/<scene>/<step>.log
    <root>/benchmarks/<rule>/<job>.tsv   (Snakemake's measurement of each job: benchmarks/pipeline.py)
    <root>/accuracy/scenes/<scene>.csv, <scene>.json   (the accuracy study, per scene)
    <root>/accuracy/accuracy.csv, converged.json, error_model.json, study.json, cost_vs_n.csv,
                    claims_timestep.json, <figure>.png|.pdf
    <root>/ensembles/ensembles.json, bands.png|.pdf  (the chaotic scenes' ensembles)
    <root>/disagreements/<study>.json, <study>.png|.pdf   (each disagreement with the paper)
    <root>/design/<loading>/batches/<job>.json, search.json, scenes/<name>.yaml,
                 ensembles/<name>.json, ranking.csv, design.json, space_time.png  (the search)

Each study writes into its folder (accuracy, ensembles, disagreements, design); the code of
each is the sub-package of the same name in analysis/studies/ (docs/layout.md).

A *run* is one engine's integration of a scene: ``reference``, ``lammps``, or
``perturbed`` (the reference with the striker's speed perturbed, analysis.measure.compare).
Every function takes and returns path-like strings or Paths; given Snakemake wildcards
("{scene}") it returns the pattern, so the Snakefile and the Python code name the same files.
"""

import os
from pathlib import Path

from analysis.errors import InputError

PACKAGE = Path(__file__).resolve().parent
REPO = PACKAGE.parent  # the source checkout (for an installed package: site-packages)
# Installed from a wheel, the package holds its inputs and templates; a source checkout has
# them beside the package (an editable install too).
INSTALLED = (PACKAGE / "inputs").is_dir()
DATA = PACKAGE if INSTALLED else REPO
PACKAGED_INPUTS = DATA / "inputs"
INPUTS_VARIABLE = "GRANULAR_CONTAINERS_INPUTS"
# The environment variable naming the LAMMPS command to run (analysis.engines.lammps.installation).
LMP_VARIABLE = "GRANULAR_CONTAINERS_LMP"
# A folder: with it set, each `python -m analysis` command writes there the project modules it
# imported (analysis.cli; the pipeline tests compare them with each rule's code inputs), and
# runs in a fresh process, never the warm interpreter (analysis.warm).
RECORD_MODULES = "ANALYSIS_RECORD_MODULES"
INPUTS = Path(os.environ.get(INPUTS_VARIABLE) or PACKAGED_INPUTS).absolute()
SCHEMAS = INPUTS / "schemas"
MATERIALS = INPUTS / "materials.yaml"
SCENES = INPUTS / "scenes"
TEMPLATES = DATA / "templates"
STUDIES = INPUTS / "studies"
ACCURACY_STUDY = STUDIES / "accuracy.yaml"
ENSEMBLE_STUDY = STUDIES / "ensembles.yaml"
DISAGREEMENTS_STUDY = STUDIES / "disagreements.yaml"
DESIGN_STUDY = STUDIES / "design.yaml"
# The error model simulate --timestep auto uses: the accuracy study's fit, kept in the
# repository (the study writes a fresh one to <root>/accuracy/error_model.json).
ERROR_MODEL = STUDIES / "error_model.json"

RUNS = ("reference", "perturbed", "lammps")


def check_inputs() -> None:
    """Refuse an inputs folder (GRANULAR_CONTAINERS_INPUTS) without the files every scene
    needs, before a command reads from it."""
    missing = [f"{p.name}{'/' if p == SCHEMAS else ''}" for p in (MATERIALS, SCHEMAS)
               if not p.exists()]
    if missing:
        raise InputError(INPUTS, INPUTS_VARIABLE, f"the inputs folder has no "
                         f"{' and no '.join(missing)}",
                         f"point {INPUTS_VARIABLE} at a copy of {PACKAGED_INPUTS} "
                         "(materials.yaml, schemas/, scenes/, studies/), or unset it")

# Files of a LAMMPS work folder.
LAMMPS_INPUT, LAMMPS_DATA, LAMMPS_LOG = "in.lammps", "chain.data", "log.lammps"
LAMMPS_PROGRESS = "progress.lammps"  # the step, a line at a time, while LAMMPS runs
ATOMS_DUMP, CONTACTS_DUMP = "atoms.dump", "contacts.dump"


def scene_file(name: str, scenes_dir=SCENES) -> Path:
    return Path(scenes_dir) / f"{name}.yaml"


def run_dir(root, scene: str, run: str) -> Path:
    return Path(root) / scene / run


# Files of a run folder.
TRAJECTORY, SIGNALS, SUMMARY = "trajectory.h5md", "signals.csv", "summary.json"


def trajectory_in(folder) -> Path:
    return Path(folder) / TRAJECTORY


def signals_in(folder) -> Path:
    return Path(folder) / SIGNALS


def summary_in(folder) -> Path:
    return Path(folder) / SUMMARY


# A folder of the run command (or a pipeline scene's folder): one run folder per engine,
# named by the engine, beside comparison.json and figures/; `simulate` and `plot` write
# figures/ inside a single run folder too.
COMPARISON, FIGURES = "comparison.json", "figures"


def engine_in(folder, engine: str) -> Path:
    return Path(folder) / engine


def comparison_in(folder) -> Path:
    return Path(folder) / COMPARISON


def figures_in(folder) -> Path:
    return Path(folder) / FIGURES


def trajectory(root, scene: str, run: str) -> Path:
    return trajectory_in(run_dir(root, scene, run))


def signals(root, scene: str, run: str) -> Path:
    return signals_in(run_dir(root, scene, run))


def summary(root, scene: str, run: str) -> Path:
    return summary_in(run_dir(root, scene, run))


def lammps_dir(root, scene: str) -> Path:
    """The LAMMPS work folder of a scene: input, data, log and dumps."""
    return run_dir(root, scene, "lammps") / "run"


def lammps_file(root, scene: str, name: str) -> Path:
    return lammps_dir(root, scene) / name


def comparison(root, scene: str) -> Path:
    return comparison_in(Path(root) / scene)


def scene_figure(root, scene: str, name: str, ext: str) -> Path:
    return figures_in(Path(root) / scene) / f"{name}.{ext}"


def summary_figure(root, name: str, ext: str) -> Path:
    return Path(root) / "figures" / f"{name}.{ext}"


def report(root) -> Path:
    return Path(root) / "report.md"


def report_page(root) -> Path:
    """The HTML report's landing page (reStructuredText: Snakemake's report renders it)."""
    return Path(root) / "report.rst"


def report_section(root, name: str) -> Path:
    """A section of the report as a page of the HTML report (analysis.report.SECTIONS)."""
    return Path(root) / "report" / f"{name}.html"


def claims(root) -> Path:
    return Path(root) / "claims.json"


def claims_timestep(root) -> Path:
    """The claims at their scenes' timesteps and at half of them (analysis.paper.claims_timestep)."""
    return accuracy_dir(root) / "claims_timestep.json"


def ensembles_file(root, name: str) -> Path:
    """A file of the ensembles (analysis.studies.ensembles.study): ensembles.json, bands.png|.pdf."""
    return Path(root) / "ensembles" / name


CAPTIONS = TEMPLATES / "captions"


def caption(figure: str) -> Path:
    """What a figure shows and what to look at (plain text, read by report.md and by the
    HTML report), by the figure's name (its file stem)."""
    return CAPTIONS / f"{figure}.rst"


def log(root, step: str, scene: str | None = None) -> Path:
    return Path(root) / "logs" / (f"{scene}/{step}.log" if scene else f"{step}.log")


def benchmark(root, rule: str, job: str = "job") -> Path:
    """Snakemake's measurement of one job of a rule (its `benchmark:` file: wall and CPU
    seconds, peak memory), summarised per rule by benchmarks/pipeline.py."""
    return benchmarks_dir(root) / rule / f"{job}.tsv"


def benchmarks_dir(root) -> Path:
    return Path(root) / "benchmarks"


def accuracy_dir(root) -> Path:
    return Path(root) / "accuracy"


def accuracy_scene(root, scene: str, ext: str) -> Path:
    """The accuracy study's rows (csv) or converged answer (json) of one scene."""
    return accuracy_dir(root) / "scenes" / f"{scene}.{ext}"


def accuracy_file(root, name: str) -> Path:
    return accuracy_dir(root) / name


def disagreements_dir(root) -> Path:
    return Path(root) / "disagreements"


def disagreement(root, study: str, ext: str = "json") -> Path:
    """A disagreement study's results (json) or figure (png, pdf)
    (analysis.studies.disagreements)."""
    return disagreements_dir(root) / f"{study}.{ext}"


# Files of the design study's folder (design_dir): the merged search, the verdict, the ranking,
# the figure (a stem: .png), and the folders of the written scenes and their ensembles.
DESIGN_SEARCH, DESIGN_RECORD, DESIGN_RANKING = "search.json", "design.json", "ranking.csv"
DESIGN_FIGURE, DESIGN_SCENES, DESIGN_ENSEMBLES = "space_time", "scenes", "ensembles"
# Files of the ensembles' folder (ensembles_file): the record and the bands figure (a stem).
ENSEMBLES_RECORD, ENSEMBLES_FIGURE = "ensembles.json", "bands"


def design_dir(root) -> Path:
    """The design study's results (analysis.studies.design.space): its jobs' parts, search.json, the
    written scenes, the ensembles, ranking.csv and design.json."""
    return Path(root) / "design"


def design_part(root, loading: str, job: str) -> Path:
    """One job of the design search: the measures of its candidates."""
    return design_dir(root) / loading / "batches" / f"{job}.json"


def design_scene(root, name: str) -> Path:
    """A scene file the design search wrote (its best arrangements and the yardsticks)."""
    return design_dir(root) / DESIGN_SCENES / f"{name}.yaml"


def design_ensemble(root, name: str) -> Path:
    """A written design scene's realisations in both engines (ensemble loadings)."""
    return design_dir(root) / DESIGN_ENSEMBLES / f"{name}.json"

def design_file(root, name: str) -> Path:
    """A file of the design folder: DESIGN_SEARCH, DESIGN_RECORD, DESIGN_RANKING, or the
    figure DESIGN_FIGURE with its suffix."""
    return design_dir(root) / name
