# The reproduction pipeline of Daraio et al., PRL 96, 058002 (2006): every scene in LAMMPS and
# in the reference integrator, compared, plotted and reported against the paper's claims.
# Run from the repository root: `make reproduce` (or `snakemake --cores 2` inside .venv).
# Only wiring lives here; every step is a command of the analysis package.

import sys
from pathlib import Path

from analysis.errors import InputError
from analysis.inputs import validate
from analysis.trajectory import ENGINES as TRAJECTORY_ENGINES


configfile: "inputs/pipeline.yaml"


ALL_SCENES = sorted(p.stem for p in Path("inputs/scenes").glob("*.yaml"))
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

# Figures across scenes need these scenes; they are made only when all are selected.
SUMMARY_SCENES = [
    "uniform_steel_solitary",
    "single_container_solitary",
    "double_container_solitary",
    "double_container_precompressed_solitary",
    "single_container_shock",
    "double_container_shock",
]
SUMMARY_FIGURES = (
    expand("results/figures/{name}.{ext}", name=["soft_energy", "wall_forces"], ext=["png", "pdf"])
    if set(SUMMARY_SCENES) <= set(SCENES)
    else []
)
SCENE_FIGURES = expand(
    "results/{scene}/figures/{name}.{ext}",
    scene=SCENES,
    name=["forces", "space_time"],
    ext=["png", "pdf"],
)
TEMPLATES = sorted(str(p) for p in Path("templates").rglob("*.lmp.j2")) + [
    "templates/chain.data.j2"
]
ENV = "envs/pipeline.yaml"
ENGINES = list(TRAJECTORY_ENGINES)


def code(*modules):
    """The analysis modules a rule's output depends on: editing one reruns the rule."""
    return [f"analysis/{m}.py" for m in modules]


MODEL = code("scene", "model", "effects", "hertz", "materials", "inputs") + [
    "inputs/materials.yaml",
    "inputs/schemas/scene.schema.json",
]


wildcard_constraints:
    scene=r"[A-Za-z0-9_.-]+",
    engine="reference|lammps|perturbed",


rule all:
    input:
        "results/report.md",


rule integrate_reference:
    input:
        scene="inputs/scenes/{scene}.yaml",
        code=MODEL + code("reference", "trajectory"),
    output:
        trajectory="results/{scene}/reference/trajectory.npz",
    log:
        "results/logs/{scene}/integrate_reference.log",
    conda:
        ENV
    shell:
        "python -m analysis integrate {input.scene} --out {output.trajectory} > {log} 2>&1"


rule integrate_perturbed:
    # The reference with the striker's speed scaled by 1 + 1e-12: where it departs from the
    # unperturbed run, the scene is chaotic and two correct codes may part (analysis.compare).
    input:
        scene="inputs/scenes/{scene}.yaml",
        code=MODEL + code("reference", "trajectory"),
    output:
        trajectory="results/{scene}/perturbed/trajectory.npz",
    params:
        perturbation=1e-12,
    log:
        "results/logs/{scene}/integrate_perturbed.log",
    conda:
        ENV
    shell:
        "python -m analysis integrate {input.scene} --perturb {params.perturbation}"
        " --out {output.trajectory} > {log} 2>&1"


rule render_lammps:
    input:
        scene="inputs/scenes/{scene}.yaml",
        templates=TEMPLATES,
        code=MODEL + code("lammps", "templating"),
    output:
        lmp="results/{scene}/lammps/run/in.lammps",
        data="results/{scene}/lammps/run/chain.data",
    params:
        workdir=subpath(output.lmp, parent=True),
    log:
        "results/logs/{scene}/render_lammps.log",
    conda:
        ENV
    shell:
        "python -m analysis render {input.scene} --out {params.workdir} > {log} 2>&1"


rule run_lammps:
    input:
        lmp="results/{scene}/lammps/run/in.lammps",
        data="results/{scene}/lammps/run/chain.data",
    output:
        atoms="results/{scene}/lammps/run/atoms.dump",
        contacts="results/{scene}/lammps/run/contacts.dump",
        lammps_log="results/{scene}/lammps/run/log.lammps",
    params:
        workdir=subpath(input.lmp, parent=True),
    log:
        "results/logs/{scene}/run_lammps.log",
    conda:
        ENV
    resources:
        runtime=30,
    shell:
        "python -m analysis run-lammps {params.workdir} > {log} 2>&1"


rule parse_lammps:
    input:
        scene="inputs/scenes/{scene}.yaml",
        atoms="results/{scene}/lammps/run/atoms.dump",
        contacts="results/{scene}/lammps/run/contacts.dump",
        lammps_log="results/{scene}/lammps/run/log.lammps",
        code=MODEL + code("dumps", "trajectory"),
    output:
        trajectory="results/{scene}/lammps/trajectory.npz",
    params:
        workdir=subpath(input.atoms, parent=True),
    log:
        "results/logs/{scene}/parse_lammps.log",
    conda:
        ENV
    shell:
        "python -m analysis parse {input.scene} {params.workdir} --out {output.trajectory} > {log} 2>&1"


rule signals:
    input:
        scene="inputs/scenes/{scene}.yaml",
        trajectory="results/{scene}/{engine}/trajectory.npz",
        code=MODEL + code("observables"),
    output:
        signals="results/{scene}/{engine}/signals.csv",
        summary="results/{scene}/{engine}/summary.json",
    params:
        out=subpath(output.signals, parent=True),
    log:
        "results/logs/{scene}/signals_{engine}.log",
    conda:
        ENV
    shell:
        "python -m analysis signals {input.scene} {input.trajectory} --out {params.out} > {log} 2>&1"


rule compare:
    input:
        lammps="results/{scene}/lammps/signals.csv",
        lammps_summary="results/{scene}/lammps/summary.json",
        reference="results/{scene}/reference/signals.csv",
        reference_summary="results/{scene}/reference/summary.json",
        perturbed="results/{scene}/perturbed/signals.csv",
        code=code("compare", "metrics"),
    output:
        comparison="results/{scene}/comparison.json",
    params:
        lammps=subpath(input.lammps, parent=True),
        reference=subpath(input.reference, parent=True),
        perturbed=subpath(input.perturbed, parent=True),
    log:
        "results/logs/{scene}/compare.log",
    conda:
        ENV
    shell:
        "python -m analysis compare --lammps {params.lammps} --reference {params.reference}"
        " --perturbed {params.perturbed} --out {output.comparison} > {log} 2>&1"


rule scene_figures:
    input:
        scene="inputs/scenes/{scene}.yaml",
        signals=expand("results/{{scene}}/{engine}/signals.csv", engine=ENGINES),
        trajectories=expand(
            "results/{{scene}}/{engine}/trajectory.npz", engine=ENGINES
        ),
        comparison="results/{scene}/comparison.json",
        code=code("figures"),
    output:
        forces=report("results/{scene}/figures/forces.png", category="Scenes", subcategory="{scene}"),
        forces_pdf="results/{scene}/figures/forces.pdf",
        space_time=report(
            "results/{scene}/figures/space_time.png", category="Scenes", subcategory="{scene}"
        ),
        space_time_pdf="results/{scene}/figures/space_time.pdf",
    params:
        out=subpath(output.forces, parent=True),
    log:
        "results/logs/{scene}/scene_figures.log",
    conda:
        ENV
    shell:
        "python -m analysis scene-figures {input.scene} --results results --out-dir {params.out}"
        " --comparison {input.comparison} > {log} 2>&1"


rule summary_figures:
    input:
        signals=expand(
            "results/{scene}/{engine}/signals.csv",
            scene=SUMMARY_SCENES,
            engine=ENGINES,
        ),
        code=code("figures", "claims"),
    output:
        soft_energy=report("results/figures/soft_energy.png", category="Across scenes"),
        soft_energy_pdf="results/figures/soft_energy.pdf",
        wall_forces=report("results/figures/wall_forces.png", category="Across scenes"),
        wall_forces_pdf="results/figures/wall_forces.pdf",
    log:
        "results/logs/summary_figures.log",
    conda:
        ENV
    shell:
        "python -m analysis summary-figures --results results --out-dir results/figures > {log} 2>&1"


rule report:
    input:
        comparisons=expand("results/{scene}/comparison.json", scene=SCENES),
        trajectories=expand(
            "results/{scene}/{engine}/trajectory.npz", scene=SCENES, engine=ENGINES
        ),
        figures=SUMMARY_FIGURES + SCENE_FIGURES,
        code=code("report", "claims", "metrics") + ["templates/report.md.j2"],
    output:
        report=report("results/report.md", category="Report"),
        claims="results/claims.json",
    params:
        scenes=SCENES,
        pngs=[f for f in SUMMARY_FIGURES + SCENE_FIGURES if f.endswith(".png")],
    log:
        "results/logs/report.log",
    conda:
        ENV
    shell:
        "python -m analysis report --results results --scenes {params.scenes}"
        " --figures {params.pngs} --out {output.report} > {log} 2>&1"
