# The design search (`snakemake design`, when the config names the study).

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
        benchmark:
            paths.benchmark(R, "design_job", "{loading}_{job}"),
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
            search=paths.design_file(R, paths.DESIGN_SEARCH),
            scenes=[paths.design_scene(R, n) for names in DESIGN_SCENES.values() for n in names],
        log:
            paths.log(R, "design_rank"),
        benchmark:
            paths.benchmark(R, "design_rank"),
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
            lmp=LMP,
        log:
            paths.log(R, "design_ensemble", "{scene}"),
        benchmark:
            paths.benchmark(R, "design_ensemble", "{scene}"),
        conda:
            ENV
        shell:
            "python -m analysis design-ensemble {input.scene} --config {input.config}"
            " --loading {params.loading} --out {output} {params.lmp} > {log} 2>&1"


    rule design:
        # `snakemake design` (not in rule all): the search, its best scenes and the yardsticks
        # run in both engines by the rules above, ranked (analysis.studies.design.results).
        input:
            config=DESIGN_FILE,
            search=paths.design_file(R, paths.DESIGN_SEARCH),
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
            ranking=paths.design_file(R, paths.DESIGN_RANKING),
            record=paths.design_file(R, paths.DESIGN_RECORD),
            space_time=report(
                paths.design_file(R, f"{paths.DESIGN_FIGURE}.png"),
                caption=caption("design_space_time"),
                category="Design",
            ),
        log:
            paths.log(R, "design"),
        benchmark:
            paths.benchmark(R, "design"),
        conda:
            ENV
        shell:
            "python -m analysis design --config {input.config} --results results"
            " --out-dir results/design > {log} 2>&1"
