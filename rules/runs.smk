# Each scene in both engines (and the reference's perturbed twin), compared and plotted;
# the figures across scenes.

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
    benchmark:
        paths.benchmark(R, "reference_run", "{scene}"),
    conda:
        ENV
    shell:
        "python -m analysis reference-run {input.scene} --out {params.out}"
        " --twin-out {params.twin} > {log} 2>&1"


rule lammps_run:
    # LAMMPS: render the input from the model, run lmp, parse its dumps (deleted once read,
    # unless the config's keep_dumps is true); then, in the same process, the scene's
    # comparison with the reference runs (and their perturbed twin).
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
    params:
        out=subpath(output.trajectory, parent=True),
        keep="--keep-dumps" if config.get("keep_dumps", False) else "",
        lmp=LMP,
    log:
        paths.log(R, "lammps", "{scene}"),
    benchmark:
        paths.benchmark(R, "lammps_run", "{scene}"),
    conda:
        ENV
    resources:
        runtime=30,
    shell:
        "python -m analysis lammps-run {input.scene} --out {params.out} --results results"
        " {params.keep} {params.lmp} > {log} 2>&1"


rule scene_figures:
    # The scene's force stack and space-time map, from its runs and comparison (a chaotic
    # scene's horizon marked); each caption written from the scene (analysis.plots.captions).
    input:
        scene=scene_input,
        runs=[paths.trajectory(R, "{scene}", e) for e in ENGINES],
        comparison=paths.comparison(R, "{scene}"),
        code=step_files("scene_figures"),
    output:
        forces=report(
            paths.scene_figure(R, "{scene}", "forces", "png"),
            caption="../templates/captions/scene_forces.rst",
            category="Scenes",
            subcategory="{scene}",
        ),
        space_time=report(
            paths.scene_figure(R, "{scene}", "space_time", "png"),
            caption="../templates/captions/scene_space_time.rst",
            category="Scenes",
            subcategory="{scene}",
        ),
    params:
        **{f"{name}_caption": (lambda w, name=name: scene_captions(w)[name])
           for name in SCENE_FIGURES},
        out=subpath(output.forces, parent=True),
    log:
        paths.log(R, "scene_figures", "{scene}"),
    benchmark:
        paths.benchmark(R, "scene_figures", "{scene}"),
    conda:
        ENV
    shell:
        "python -m analysis scene-figures {input.scene} --results results --out-dir {params.out}"
        " --comparison {input.comparison} > {log} 2>&1"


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
    benchmark:
        paths.benchmark(R, "summary_figures", "{figure}"),
    conda:
        ENV
    shell:
        "python -m analysis summary-figures {wildcards.figure} --scenes {params.scenes}"
        " --results results --out-dir {params.out} > {log} 2>&1"
