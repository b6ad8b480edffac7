# The chaotic scenes as ensembles in both engines.

rule ensembles:
    # The chaotic scenes (where the reference and its perturbed twin part: known before
    # LAMMPS has run, so the ensembles start beside the LAMMPS runs) and the other scenes of
    # the claims that use them, as ensembles of perturbed realisations in both engines
    # (inputs/studies/ensembles.yaml); those claims are decided on the ensembles.
    input:
        references=[paths.trajectory(R, s, "reference") for s in SCENES],
        twins=[paths.signals(R, s, "perturbed") for s in SCENES],
        scenes=[SCENE.format(scene=s) for s in SCENES],
        config=str(paths.ENSEMBLE_STUDY.relative_to(paths.REPO)),
        code=step_files("ensembles"),
    output:
        record=paths.ensembles_file(R, paths.ENSEMBLES_RECORD),
        bands=report(
            paths.ensembles_file(R, f"{paths.ENSEMBLES_FIGURE}.png"),
            caption=caption("ensemble_bands"),
            category="Ensembles",
        ),
        pdf=paths.ensembles_file(R, f"{paths.ENSEMBLES_FIGURE}.pdf"),
    params:
        scenes=SCENES,
        out=subpath(output.record, parent=True),
        lmp=LMP,
    threads: 2
    log:
        paths.log(R, "ensembles"),
    benchmark:
        paths.benchmark(R, "ensembles"),
    conda:
        ENV
    shell:
        "python -m analysis ensembles --results results --scenes {params.scenes}"
        " --config {input.config} --out-dir {params.out} {params.lmp} > {log} 2>&1"
