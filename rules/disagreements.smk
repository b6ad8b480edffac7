# Each disagreement with the paper examined by runs (when the config names the studies).

if DISAGREEMENTS:

    rule disagreements:
        # `snakemake disagreements`: each claims-table row that disagrees with the paper,
        # examined by reference runs of its claim's scenes (analysis.studies.disagreements).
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
        benchmark:
            paths.benchmark(R, "disagreements"),
        conda:
            ENV
        shell:
            "python -m analysis disagreements --config {input.config} --results results"
            " > {log} 2>&1"
