# The reproduction pipeline of Daraio et al., PRL 96, 058002 (2006): every scene in LAMMPS and
# in the reference integrator, compared, plotted and reported against the paper's claims.
# Run from the repository root: `make reproduce` (or `snakemake --cores 2` inside .venv).
# Only wiring lives here: every step is a function of analysis.pipeline.steps run through
# `python -m analysis <step>`, file names come from analysis.paths, and each rule's code
# inputs are the files its step imports (analysis.pipeline.dependencies), so editing a
# module reruns exactly the rules that use it.

import re
import sys
from pathlib import Path

from analysis import paths
from analysis.engines import ENGINES
from analysis.errors import InputError
from analysis.measure.compare import PERTURBATION
from analysis.studies.accuracy.figures import FIGURES as ACCURACY_FIGURE_NAMES
from analysis.captions import caption as figure_caption
from analysis.studies.design import space as design
from analysis.studies.disagreements.study import study_scenes
from analysis.pipeline.dependencies import module_files, step_files
from analysis.setup.scenes import figure_scenes
from analysis.setup.schema import load_validated, validate


configfile: "inputs/pipeline.yaml"


R = "results"  # the results root (also spelled in the shell commands, as Snakemake's lint asks)
NAME = re.compile(r"[A-Za-z0-9_.-]+")  # a scene's file stem: the scene wildcard's pattern
ALL_SCENES, BAD_NAMES = [], []
for p in sorted(Path("inputs/scenes").glob("*.yaml")):
    (ALL_SCENES if NAME.fullmatch(p.stem) else BAD_NAMES).append(p.stem)
for stem in BAD_NAMES:  # reported by name and left out; the other scenes still run
    print(
        f"error: inputs/scenes/{stem}.yaml: name: the file name has characters outside "
        "[A-Za-z0-9_.-]; fix: rename the file (and its name key); this scene is not run",
        file=sys.stderr,
    )
try:
    validate(config, "pipeline.schema.json", "inputs/pipeline.yaml")
    SCENES = ALL_SCENES if config["scenes"] == "all" else list(config["scenes"])
    UNKNOWN = sorted(set(SCENES) - set(ALL_SCENES))
    if UNKNOWN:
        raise InputError(
            "inputs/pipeline.yaml",
            "scenes",
            f"unknown scene(s) {', '.join(UNKNOWN)}",
            "use file stems of inputs/scenes/*.yaml, or 'all'",
        )
    STUDY_FILE = config.get(
        "accuracy_study", str(paths.ACCURACY_STUDY.relative_to(paths.REPO))
    )
    if not Path(STUDY_FILE).is_file():
        raise InputError(
            "inputs/pipeline.yaml",
            "accuracy_study",
            f"{STUDY_FILE} is not a file",
            "give the path of the accuracy study's YAML file",
        )
    STUDY = load_validated(STUDY_FILE, "accuracy.schema.json")
    MISSING = sorted(set(STUDY["scenes"]) - set(ALL_SCENES))
    if MISSING:
        raise InputError(
            STUDY_FILE,
            "scenes",
            f"unknown scene(s) {', '.join(MISSING)}",
            "use file stems of inputs/scenes/*.yaml",
        )
    # The disagreement studies run when the config names their file: its keys are the studies.
    DISAGREEMENTS_FILE = config.get("disagreements_study")
    DISAGREEMENTS = []
    if DISAGREEMENTS_FILE:
        DISAGREEMENTS = list(load_validated(DISAGREEMENTS_FILE, "disagreements.schema.json"))
        MISSING = sorted(set(study_scenes()) - set(ALL_SCENES))
        if MISSING:
            raise InputError(
                "inputs/pipeline.yaml",
                "disagreements_study",
                f"the studies need scene(s) {', '.join(MISSING)}, not in inputs/scenes/",
                "restore those scene files, or drop the key to skip the studies",
            )
    # The design study (`snakemake design`) when the config names its file: its jobs and the
    # scenes it writes, by name.
    DESIGN_FILE = config.get("design_study")
    DESIGN_JOBS, DESIGN_SCENES, DESIGN_ENSEMBLES, DESIGN_INPUTS = {}, {}, [], []
    if DESIGN_FILE:
        DESIGN = design.load_config(DESIGN_FILE)
        DESIGN_JOBS = design.jobs(DESIGN)
        DESIGN_SCENES = design.written_names(DESIGN)
        DESIGN_ENSEMBLES = [n for l, names in DESIGN_SCENES.items()
                            if "ensemble" in DESIGN["loadings"][l] for n in names]
        DESIGN_INPUTS = sorted({"inputs/materials.yaml",
                                str(paths.ENSEMBLE_STUDY.relative_to(paths.REPO)),
                                *(str(paths.scene_file(l["base_scene"], "inputs/scenes"))
                                  for l in DESIGN["loadings"].values()),
                                *(str(paths.scene_file(s, "inputs/scenes"))
                                  for s in DESIGN["yardsticks"].values())})
    # Each figure across scenes -> the selected scenes whose files list it (their figures key).
    FIGURE_SCENES = figure_scenes(paths.scene_file(s, "inputs/scenes") for s in SCENES)
except InputError as error:
    sys.exit(f"error: {error}")

# A figure across scenes is made when a selected scene lists it.
SUMMARY_PNGS = [str(paths.summary_figure(R, name, "png")) for name in FIGURE_SCENES]
SCENE_PNGS = [
    str(paths.scene_figure(R, scene, name, "png"))
    for scene in SCENES
    for name in ("forces", "space_time")
]
ENV = "envs/pipeline.yaml"
SCENE = "inputs/scenes/{scene}.yaml"


def scene_input(wildcards):
    """A scene's file: inputs/scenes/, or the design search's results/design/scenes/."""
    if wildcards.scene in ALL_SCENES:
        return SCENE.format(scene=wildcards.scene)
    return str(paths.design_scene(R, wildcards.scene))


def lammps_file(name):
    return paths.lammps_file(R, "{scene}", name)


wildcard_constraints:
    scene=NAME.pattern,


ACCURACY_OUT = {
    "table": paths.accuracy_file(R, "accuracy.csv"),
    "converged": paths.accuracy_file(R, "converged.json"),
    "error_model": paths.accuracy_file(R, "error_model.json"),
    "study": paths.accuracy_file(R, "study.json"),
}
ACCURACY_PNGS = [str(paths.accuracy_file(R, f"{n}.png")) for n in ACCURACY_FIGURE_NAMES]


def caption(figure):
    """A figure's caption file (templates/captions/), for its entry in the HTML report."""
    return str(paths.caption(figure).relative_to(paths.REPO))


# The HTML report (`snakemake --report`, in `make reproduce`) opens on this page, which the
# report rule writes: the workflow, the claims table, the cross-code check, provenance.
report: str(paths.report_page(R))


rule all:
    input:
        paths.report(R),


rule reference_run:
    # The reference integrator's run, and its twin with the striker's speed scaled by
    # 1 + PERTURBATION: where the twin departs from the run, the scene is chaotic
    # (analysis.measure.compare). One process for both: the kernel is loaded once.
    input:
        scene=scene_input,
        code=step_files("reference_run"),
    output:
        trajectory=paths.trajectory(R, "{scene}", "reference"),
        summary=paths.summary(R, "{scene}", "reference"),
        twin_signals=paths.signals(R, "{scene}", "perturbed"),  # signals only: see steps
        twin_summary=paths.summary(R, "{scene}", "perturbed"),
    params:
        out=subpath(output.trajectory, parent=True),
        twin=subpath(output.twin_signals, parent=True),
    log:
        paths.log(R, "reference", "{scene}"),
    conda:
        ENV
    shell:
        "python -m analysis reference-run {input.scene} --out {params.out}"
        " --twin-out {params.twin} > {log} 2>&1"


rule lammps_run:
    # LAMMPS: render the input from the model, run lmp, parse its dumps (deleted once read,
    # unless the config's keep_dumps is true); then, in the same process, the scene's
    # comparison with the reference runs (and their perturbed twin) and its figures.
    input:
        scene=scene_input,
        reference=[
            paths.summary(R, "{scene}", "reference"),
            paths.trajectory(R, "{scene}", "reference"),
            paths.summary(R, "{scene}", "perturbed"),
            paths.signals(R, "{scene}", "perturbed"),
        ],
        code=step_files("lammps_run"),
    output:
        trajectory=paths.trajectory(R, "{scene}", "lammps"),
        summary=paths.summary(R, "{scene}", "lammps"),
        lammps_input=lammps_file(paths.LAMMPS_INPUT),
        lammps_log=lammps_file(paths.LAMMPS_LOG),
        comparison=paths.comparison(R, "{scene}"),
        forces=report(
            paths.scene_figure(R, "{scene}", "forces", "png"),
            caption=caption("forces"),
            category="Scenes",
            subcategory="{scene}",
        ),
        space_time=report(
            paths.scene_figure(R, "{scene}", "space_time", "png"),
            caption=caption("space_time"),
            category="Scenes",
            subcategory="{scene}",
        ),
    params:
        out=subpath(output.trajectory, parent=True),
        keep="--keep-dumps" if config.get("keep_dumps", False) else "",
    log:
        paths.log(R, "lammps", "{scene}"),
    conda:
        ENV
    resources:
        runtime=30,
    shell:
        "python -m analysis lammps-run {input.scene} --out {params.out} --results results"
        " {params.keep} > {log} 2>&1"


rule summary_figures:
    input:
        scenes=lambda w: [
            paths.scene_file(s, "inputs/scenes") for s in FIGURE_SCENES[w.figure]
        ],
        trajectories=lambda w: [
            paths.trajectory(R, scene, e)
            for scene in FIGURE_SCENES[w.figure]
            for e in ENGINES
        ],
        code=step_files("summary_figures"),
    output:
        # the caption file shows params.caption: the figure's own caption (templates/captions/)
        png=report(
            paths.summary_figure(R, "{figure}", "png"),
            caption=caption("across_scenes"),
            category="Across scenes",
        ),
        pdf=paths.summary_figure(R, "{figure}", "pdf"),
    params:
        out=subpath(output.png, parent=True),
        scenes=lambda w: FIGURE_SCENES[w.figure],
        caption=lambda w: figure_caption(w.figure),
    wildcard_constraints:
        figure="|".join(FIGURE_SCENES),
    log:
        paths.log(R, "summary_figures_{figure}"),
    conda:
        ENV
    shell:
        "python -m analysis summary-figures {wildcards.figure} --scenes {params.scenes}"
        " --results results --out-dir {params.out} > {log} 2>&1"


rule accuracy_scene:
    # One scene of the accuracy study: every method over the timestep sweep, against the
    # scene's converged answer (analysis.studies.accuracy.study).
    input:
        scene=SCENE,
        config=STUDY_FILE,
        code=step_files("accuracy_scene"),
    output:
        rows=paths.accuracy_scene(R, "{scene}", "csv"),
        converged=paths.accuracy_scene(R, "{scene}", "json"),
    log:
        paths.log(R, "accuracy_scene", "{scene}"),
    conda:
        ENV
    resources:
        runtime=30,
    shell:
        "python -m analysis accuracy-scene {input.scene} --config {input.config}"
        " --out-csv {output.rows} --out-json {output.converged} > {log} 2>&1"


rule cost_scaling:
    # Cost against chain length in both engines (the benchmark; alone on the machine).
    input:
        script="benchmarks/scale.py",
        code=module_files(["analysis.engines.scaling"]),
    output:
        costs=paths.accuracy_file(R, "cost_vs_n.csv"),
    params:
        sizes=config.get("cost_sizes", [32, 100, 1000, 10000, 100000]),
    threads: 2  # alone on a 2-core machine (Snakemake caps it at --cores)
    log:
        paths.log(R, "cost_scaling"),
    conda:
        ENV
    shell:
        "python {input.script} --sizes {params.sizes} --out {output.costs} > {log} 2>&1"


rule accuracy:
    # `snakemake accuracy`: the study across its scenes (inputs/studies/accuracy.yaml).
    input:
        costs=paths.accuracy_file(R, "cost_vs_n.csv"),
        rows=[paths.accuracy_scene(R, s, "csv") for s in STUDY["scenes"]],
        converged=[paths.accuracy_scene(R, s, "json") for s in STUDY["scenes"]],
        config=STUDY_FILE,
        code=step_files("accuracy"),
    output:
        **ACCURACY_OUT,
        **{
            name: report(png, caption=caption(name), category="Accuracy")
            for name, png in zip(ACCURACY_FIGURE_NAMES, ACCURACY_PNGS)
        },
        pdfs=[p.replace(".png", ".pdf") for p in ACCURACY_PNGS],
    params:
        scenes=STUDY["scenes"],
        out=subpath(output.table, parent=True),
    log:
        paths.log(R, "accuracy"),
    conda:
        ENV
    shell:
        "python -m analysis accuracy --scenes {params.scenes} --config {input.config}"
        " --results results --costs {input.costs} --out-dir {params.out} > {log} 2>&1"


rule ensembles:
    # The chaotic scenes (their comparison says so) and the other scenes of the claims that
    # use them, as ensembles of perturbed realisations in both engines (inputs/studies/
    # ensembles.yaml); those claims are decided on the ensembles.
    input:
        comparisons=[paths.comparison(R, s) for s in SCENES],
        scenes=[SCENE.format(scene=s) for s in SCENES],
        config=str(paths.ENSEMBLE_STUDY.relative_to(paths.REPO)),
        code=step_files("ensembles"),
    output:
        record=paths.ensembles_file(R, "ensembles.json"),
        bands=report(
            paths.ensembles_file(R, "bands.png"),
            caption=caption("ensemble_bands"),
            category="Ensembles",
        ),
        pdf=paths.ensembles_file(R, "bands.pdf"),
    params:
        scenes=SCENES,
        out=subpath(output.record, parent=True),
    threads: 2
    log:
        paths.log(R, "ensembles"),
    conda:
        ENV
    shell:
        "python -m analysis ensembles --results results --scenes {params.scenes}"
        " --config {input.config} --out-dir {params.out} > {log} 2>&1"


rule claims_timestep:
    # Every claim on reference runs at its scenes' timesteps and at half of them: the
    # timestep error each claim carries (the two engines share it at the same timestep).
    input:
        scenes=[SCENE.format(scene=s) for s in SCENES],
        code=step_files("claims_timestep"),
    output:
        paths.claims_timestep(R),
    params:
        scenes=SCENES,
    log:
        paths.log(R, "claims_timestep"),
    conda:
        ENV
    shell:
        "python -m analysis claims-timestep --scenes {params.scenes} --out {output} > {log} 2>&1"


if DISAGREEMENTS:

    rule disagreements:
        # `snakemake disagreements`: each claims-table row that disagrees with the paper,
        # examined by reference runs of its claim's scenes (analysis.studies.disagreements.study).
        input:
            config=DISAGREEMENTS_FILE,
            scenes=[SCENE.format(scene=s) for s in study_scenes()],
            code=step_files("disagreements"),
        output:
            results=[paths.disagreement(R, s) for s in DISAGREEMENTS],
            **{
                s: report(
                    paths.disagreement(R, s, "png"),
                    caption=caption(s),
                    category="Disagreements",
                )
                for s in DISAGREEMENTS
            },
            pdfs=[paths.disagreement(R, s, "pdf") for s in DISAGREEMENTS],
        log:
            paths.log(R, "disagreements"),
        conda:
            ENV
        shell:
            "python -m analysis disagreements --config {input.config} --results results"
            " > {log} 2>&1"


if DESIGN_JOBS:

    rule design_job:
        # One job of the design search (inputs/studies/design.yaml): an exhaustive batch of
        # arrangements or an annealing start of one loading (analysis.studies.design.search).
        input:
            config=DESIGN_FILE,
            studies=DESIGN_INPUTS,
            code=step_files("design_job"),
        output:
            paths.design_part(R, "{loading}", "{job}"),
        wildcard_constraints:
            loading="|".join(DESIGN_JOBS),
            job=r"[0-9]+|anneal_[0-9]+",
        log:
            paths.log(R, "design_{job}", "design_{loading}"),
        conda:
            ENV
        shell:
            "python -m analysis design-job --config {input.config} --loading {wildcards.loading}"
            " --job {wildcards.job} --out {output} --threads {threads} > {log} 2>&1"


    rule design_rank:
        # The jobs merged into one ranking per loading; the best arrangements and the yardsticks
        # written as scene files (at the recommended timestep) that the rules above then run.
        input:
            parts=[paths.design_part(R, l, j) for l, jobs in DESIGN_JOBS.items() for j in jobs],
            config=DESIGN_FILE,
            studies=DESIGN_INPUTS,
            code=step_files("design_rank"),
        output:
            search=paths.design_dir(R) / "search.json",
            scenes=[paths.design_scene(R, n) for names in DESIGN_SCENES.values() for n in names],
        log:
            paths.log(R, "design_rank"),
        conda:
            ENV
        shell:
            "python -m analysis design-rank --config {input.config} --parts {input.parts}"
            " --out-dir results/design > {log} 2>&1"


    rule design_ensemble:
        # A written scene of an ensemble loading (the shock): its realisations in both engines.
        input:
            scene=paths.design_scene(R, "{scene}"),
            config=DESIGN_FILE,
            studies=DESIGN_INPUTS,
            code=step_files("design_ensemble"),
        output:
            paths.design_ensemble(R, "{scene}"),
        params:
            loading=lambda w: design.loading_of(w.scene),
        log:
            paths.log(R, "design_ensemble", "{scene}"),
        conda:
            ENV
        shell:
            "python -m analysis design-ensemble {input.scene} --config {input.config}"
            " --loading {params.loading} --out {output} > {log} 2>&1"


    rule design:
        # `snakemake design` (not in rule all): the search, its best scenes and the yardsticks
        # run in both engines by the rules above, ranked (analysis.studies.design.results).
        input:
            config=DESIGN_FILE,
            search=paths.design_dir(R) / "search.json",
            comparisons=[paths.comparison(R, n) for names in DESIGN_SCENES.values() for n in names],
            trajectories=[
                paths.trajectory(R, n, e)
                for names in DESIGN_SCENES.values()
                for n in names
                for e in ENGINES
            ],
            ensembles=[paths.design_ensemble(R, n) for n in DESIGN_ENSEMBLES],
            code=step_files("design"),
        output:
            ranking=paths.design_dir(R) / "ranking.csv",
            record=paths.design_dir(R) / "design.json",
            space_time=report(
                paths.design_dir(R) / "space_time.png",
                caption=caption("design_space_time"),
                category="Design",
            ),
        log:
            paths.log(R, "design"),
        conda:
            ENV
        shell:
            "python -m analysis design --config {input.config} --results results"
            " --out-dir results/design > {log} 2>&1"


# The report's design section is written whenever the design study has run.
DESIGN_DONE = DESIGN_JOBS and (paths.design_dir(R) / "design.json").is_file()


rule report:
    input:
        design=[paths.design_dir(R) / "design.json", paths.design_dir(R) / "space_time.png"]
        if DESIGN_DONE
        else [],
        disagreements=[
            paths.disagreement(R, s, ext) for s in DISAGREEMENTS for ext in ("json", "png")
        ],
        claims_timestep=paths.claims_timestep(R),
        ensembles=paths.ensembles_file(R, "ensembles.json"),
        ensemble_bands=paths.ensembles_file(R, "bands.png"),
        accuracy=list(ACCURACY_OUT.values()),
        accuracy_figures=ACCURACY_PNGS,
        comparisons=[paths.comparison(R, scene) for scene in SCENES],
        trajectories=[
            paths.trajectory(R, scene, e) for scene in SCENES for e in ENGINES
        ],
        figures=SUMMARY_PNGS + SCENE_PNGS,
        code=step_files("report"),
    output:
        report=report(paths.report(R), category="Report"),
        page=paths.report_page(R),
        claims=paths.claims(R),
    params:
        scenes=SCENES,
    log:
        paths.log(R, "report"),
    conda:
        ENV
    shell:
        "python -m analysis report --results results --scenes {params.scenes}"
        " --figures {input.figures} --out {output.report} > {log} 2>&1"
