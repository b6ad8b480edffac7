# The accuracy study: every method against a converged answer, per scene, then across scenes
# with the cost benchmark.

from analysis.studies.accuracy import FIGURES as ACCURACY_FIGURE_NAMES

ACCURACY_OUT = {
    "table": paths.accuracy_file(R, "accuracy.csv"),
    "converged": paths.accuracy_file(R, "converged.json"),
    "error_model": paths.accuracy_file(R, "error_model.json"),
    "study": paths.accuracy_file(R, "study.json"),
}
ACCURACY_PNGS = [str(paths.accuracy_file(R, f"{n}.png")) for n in ACCURACY_FIGURE_NAMES]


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
    params:
        lmp=LMP,
    priority: 40  # the accuracy chain first (cost_scaling)
    log:
        paths.log(R, "accuracy_scene", "{scene}"),
    benchmark:
        paths.benchmark(R, "accuracy_scene", "{scene}"),
    conda:
        ENV
    resources:
        runtime=30,
    shell:
        "python -m analysis accuracy-scene {input.scene} --config {input.config}"
        " --out-csv {output.rows} --out-json {output.converged} {params.lmp} > {log} 2>&1"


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
    # The accuracy chain first (this benchmark, the scenes' studies, their summary; the
    # pipeline's longest chain of single-core jobs): the summary then runs beside the other
    # jobs, not alone after the ensembles with one core idle. This benchmark outweighs the two
    # scene studies that would otherwise take both cores at the start (Snakemake picks the
    # jobs of the largest summed priority), so it runs first, on a machine still quiet.
    priority: 100
    log:
        paths.log(R, "cost_scaling"),
    benchmark:
        paths.benchmark(R, "cost_scaling"),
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
    priority: 40  # the accuracy chain first (cost_scaling)
    log:
        paths.log(R, "accuracy"),
    benchmark:
        paths.benchmark(R, "accuracy"),
    conda:
        ENV
    shell:
        "python -m analysis accuracy --scenes {params.scenes} --config {input.config}"
        " --results results --costs {input.costs} --out-dir {params.out} > {log} 2>&1"
