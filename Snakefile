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
from analysis.engines.trajectory import ENGINES
from analysis.errors import InputError
from analysis.measure.compare import PERTURBATION
from analysis.paper.figures import SUMMARY_FIGURES
from analysis.pipeline.dependencies import step_files
from analysis.setup.schema import validate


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
except InputError as error:
    sys.exit(f"error: {error}")

# A figure across scenes is made when all the scenes it needs are selected.
SUMMARY_PNGS = [
    str(paths.summary_figure(R, name, "png"))
    for name, needs in SUMMARY_FIGURES.items()
    if set(needs) <= set(SCENES)
]
SCENE_PNGS = [
    str(paths.scene_figure(R, scene, name, "png"))
    for scene in SCENES
    for name in ("forces", "space_time")
]
ENV = "envs/pipeline.yaml"
SCENE = "inputs/scenes/{scene}.yaml"


def lammps_file(name):
    return paths.lammps_file(R, "{scene}", name)


wildcard_constraints:
    scene=NAME.pattern,
    run="|".join(paths.RUNS),


rule all:
    input:
        paths.report(R),


rule integrate_reference:
    input:
        scene=SCENE,
        code=step_files("integrate"),
    output:
        trajectory=paths.trajectory(R, "{scene}", "reference"),
    log:
        paths.log(R, "integrate_reference", "{scene}"),
    conda:
        ENV
    shell:
        "python -m analysis integrate {input.scene} --out {output.trajectory} > {log} 2>&1"


rule integrate_perturbed:
    # The reference with the striker's speed scaled by 1 + PERTURBATION: where it departs
    # from the unperturbed run, the scene is chaotic (analysis.measure.compare).
    input:
        scene=SCENE,
        code=step_files("integrate"),
    output:
        trajectory=paths.trajectory(R, "{scene}", "perturbed"),
    params:
        perturbation=PERTURBATION,
    log:
        paths.log(R, "integrate_perturbed", "{scene}"),
    conda:
        ENV
    shell:
        "python -m analysis integrate {input.scene} --perturb {params.perturbation}"
        " --out {output.trajectory} > {log} 2>&1"


rule render_lammps:
    input:
        scene=SCENE,
        code=step_files("render"),
    output:
        lmp=lammps_file(paths.LAMMPS_INPUT),
        data=lammps_file(paths.LAMMPS_DATA),
    params:
        workdir=subpath(output.lmp, parent=True),
    log:
        paths.log(R, "render_lammps", "{scene}"),
    conda:
        ENV
    shell:
        "python -m analysis render {input.scene} --out {params.workdir} > {log} 2>&1"


rule run_lammps:
    input:
        lmp=lammps_file(paths.LAMMPS_INPUT),
        data=lammps_file(paths.LAMMPS_DATA),
        code=step_files("run_lammps"),
    output:
        atoms=lammps_file(paths.ATOMS_DUMP),
        contacts=lammps_file(paths.CONTACTS_DUMP),
        lammps_log=lammps_file(paths.LAMMPS_LOG),
    params:
        workdir=subpath(input.lmp, parent=True),
    log:
        paths.log(R, "run_lammps", "{scene}"),
    conda:
        ENV
    resources:
        runtime=30,
    shell:
        "python -m analysis run-lammps {params.workdir} > {log} 2>&1"


rule parse_lammps:
    input:
        scene=SCENE,
        atoms=lammps_file(paths.ATOMS_DUMP),
        contacts=lammps_file(paths.CONTACTS_DUMP),
        lammps_log=lammps_file(paths.LAMMPS_LOG),
        code=step_files("parse"),
    output:
        trajectory=paths.trajectory(R, "{scene}", "lammps"),
    params:
        workdir=subpath(input.atoms, parent=True),
    log:
        paths.log(R, "parse_lammps", "{scene}"),
    conda:
        ENV
    shell:
        "python -m analysis parse {input.scene} {params.workdir} --out {output.trajectory} > {log} 2>&1"


rule signals:
    input:
        scene=SCENE,
        trajectory=paths.trajectory(R, "{scene}", "{run}"),
        code=step_files("signals"),
    output:
        signals=paths.signals(R, "{scene}", "{run}"),
        summary=paths.summary(R, "{scene}", "{run}"),
    params:
        out=subpath(output.signals, parent=True),
    log:
        paths.log(R, "signals_{run}", "{scene}"),
    conda:
        ENV
    shell:
        "python -m analysis signals {input.scene} {input.trajectory} --out {params.out} > {log} 2>&1"


rule compare:
    input:
        lammps=paths.signals(R, "{scene}", "lammps"),
        lammps_summary=paths.summary(R, "{scene}", "lammps"),
        reference=paths.signals(R, "{scene}", "reference"),
        reference_summary=paths.summary(R, "{scene}", "reference"),
        perturbed=paths.signals(R, "{scene}", "perturbed"),
        code=step_files("compare"),
    output:
        comparison=paths.comparison(R, "{scene}"),
    params:
        lammps=subpath(input.lammps, parent=True),
        reference=subpath(input.reference, parent=True),
        perturbed=subpath(input.perturbed, parent=True),
    log:
        paths.log(R, "compare", "{scene}"),
    conda:
        ENV
    shell:
        "python -m analysis compare --lammps {params.lammps} --reference {params.reference}"
        " --perturbed {params.perturbed} --out {output.comparison} > {log} 2>&1"


rule scene_figures:
    input:
        scene=SCENE,
        signals=[paths.signals(R, "{scene}", e) for e in ENGINES],
        trajectories=[paths.trajectory(R, "{scene}", e) for e in ENGINES],
        comparison=paths.comparison(R, "{scene}"),
        code=step_files("scene_figures"),
    output:
        forces=report(
            paths.scene_figure(R, "{scene}", "forces", "png"),
            category="Scenes",
            subcategory="{scene}",
        ),
        forces_pdf=paths.scene_figure(R, "{scene}", "forces", "pdf"),
        space_time=report(
            paths.scene_figure(R, "{scene}", "space_time", "png"),
            category="Scenes",
            subcategory="{scene}",
        ),
        space_time_pdf=paths.scene_figure(R, "{scene}", "space_time", "pdf"),
    params:
        out=subpath(output.forces, parent=True),
    log:
        paths.log(R, "scene_figures", "{scene}"),
    conda:
        ENV
    shell:
        "python -m analysis scene-figures {input.scene} --results results --out-dir {params.out}"
        " --comparison {input.comparison} > {log} 2>&1"


rule summary_figures:
    input:
        signals=lambda w: [
            paths.signals(R, scene, e)
            for scene in SUMMARY_FIGURES[w.figure]
            for e in ENGINES
        ],
        code=step_files("summary_figures"),
    output:
        png=report(paths.summary_figure(R, "{figure}", "png"), category="Across scenes"),
        pdf=paths.summary_figure(R, "{figure}", "pdf"),
    params:
        out=subpath(output.png, parent=True),
    wildcard_constraints:
        figure="|".join(SUMMARY_FIGURES),
    log:
        paths.log(R, "summary_figures_{figure}"),
    conda:
        ENV
    shell:
        "python -m analysis summary-figures {wildcards.figure} --results results"
        " --out-dir {params.out} > {log} 2>&1"


rule report:
    input:
        comparisons=[paths.comparison(R, scene) for scene in SCENES],
        trajectories=[
            paths.trajectory(R, scene, e) for scene in SCENES for e in ENGINES
        ],
        figures=SUMMARY_PNGS + SCENE_PNGS,
        code=step_files("report"),
    output:
        report=report(paths.report(R), category="Report"),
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
