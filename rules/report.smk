# The claims at half their timesteps, and the report.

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
    benchmark:
        paths.benchmark(R, "claims_timestep"),
    conda:
        ENV
    shell:
        "python -m analysis claims-timestep --scenes {params.scenes} --out {output} > {log} 2>&1"


# The report's design section is written whenever the design study has run.
DESIGN_DONE = DESIGN_JOBS and (paths.design_file(R, paths.DESIGN_RECORD)).is_file()


from analysis.report import SECTIONS
from analysis.setup.scenes import DAMPED

# The HTML report's page of each section of report.md this run makes (analysis.report.SECTIONS);
# the optional studies' sections only when they run.
RUNS_OPTIONAL = {
    "dissipation": any(s.endswith(DAMPED) and s.removesuffix(DAMPED) in SCENES for s in SCENES),
    "disagreements": bool(DISAGREEMENTS),
    "design": bool(DESIGN_DONE),
}
PAGES = [n for n, category in SECTIONS.items() if category and RUNS_OPTIONAL.get(n, True)]


rule report:
    input:
        design=[paths.design_file(R, paths.DESIGN_RECORD), paths.design_file(R, f"{paths.DESIGN_FIGURE}.png")]
        if DESIGN_DONE
        else [],
        disagreements=[
            paths.disagreement(R, s, ext) for s in DISAGREEMENTS for ext in ("json", "png")
        ],
        claims_timestep=paths.claims_timestep(R),
        ensembles=paths.ensembles_file(R, paths.ENSEMBLES_RECORD),
        ensemble_bands=paths.ensembles_file(R, f"{paths.ENSEMBLES_FIGURE}.png"),
        accuracy=list(ACCURACY_OUT.values()),
        accuracy_figures=ACCURACY_PNGS,
        comparisons=[paths.comparison(R, scene) for scene in SCENES],
        trajectories=[
            paths.trajectory(R, scene, e) for scene in SCENES for e in ENGINES
        ],
        figures=SUMMARY_PNGS + SCENE_PNGS,
        code=step_files("report"),
    output:
        report=paths.report(R),
        page=paths.report_page(R),
        claims=paths.claims(R),
        **{
            f"page_{name}": report(
                paths.report_section(R, name),
                category=SECTIONS[name],
                labels={"page": SECTIONS[name]},
            )
            for name in PAGES
        },
    params:
        scenes=SCENES,
        pages=PAGES,
    log:
        paths.log(R, "report"),
    benchmark:
        paths.benchmark(R, "report"),
    conda:
        ENV
    shell:
        "python -m analysis report --results results --scenes {params.scenes}"
        " --figures {input.figures} --out {output.report} --pages {params.pages} > {log} 2>&1"
