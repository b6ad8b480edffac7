# The reproduction pipeline of Daraio et al., PRL 96, 058002 (2006): every scene in LAMMPS and
# in the reference integrator, compared, plotted and reported against the paper's claims.
# Run from the repository root: `make reproduce` (or `snakemake --cores 2` inside .venv).
# Only wiring lives here and in rules/ (one file per stage, in the order data flows): every
# step is a function of analysis.pipeline.steps run through `python -m analysis <step>`, file
# names come from analysis.paths, and each rule's code inputs are the files its step reaches
# (analysis.pipeline.dependencies), so editing a module reruns exactly the rules that use it.
# Reading this file imports only light modules (no matplotlib, numba, scipy or pandas).

import re
import sys
from pathlib import Path

from analysis import paths, warm
from analysis.errors import InputError
from analysis.setup.scenes import figure_scenes, load as load_scene
from analysis.setup.schema import load_validated, validate
from analysis.studies.design import space as design
from analysis.studies.disagreements import study_scenes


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
    # A selected scene whose file is refused (a bad value, an unknown figure) is named and
    # left out, as a bad file name is: the other scenes still run (with --keep-going, also
    # past the studies and the report that need it, which fail on its one line).
    GOOD_SCENES = []
    for s in SCENES:
        try:
            load_scene(paths.scene_file(s, "inputs/scenes"))
        except InputError as error:
            print(f"error: {error}; this scene is not run", file=sys.stderr)
        else:
            GOOD_SCENES.append(s)
    SCENES = GOOD_SCENES
    # Each figure across scenes -> the selected scenes whose files list it (their figures key).
    FIGURE_SCENES = figure_scenes(paths.scene_file(s, "inputs/scenes") for s in SCENES)
except InputError as error:
    sys.exit(f"error: {error}")


# The HTML report (`snakemake --report`, in `make reproduce`) opens on this page, which the
# report rule writes: the workflow, the claims table, the cross-code check, provenance.
report: str(paths.report_page(R))


# The jobs' steps run in children of one warm interpreter (analysis.warm), which
# this process starts when it runs jobs here (not in a dry run, not for a cluster) and stops.
onstart:
    if config.get("warm_interpreter", True):
        warm.start(workflow, paths.log(R, "warm"))


onsuccess:
    warm.stop()


onerror:
    warm.stop()


rule all:
    input:
        paths.report(R),


include: "rules/common.smk"
include: "rules/runs.smk"
include: "rules/accuracy.smk"
include: "rules/ensembles.smk"
include: "rules/disagreements.smk"
include: "rules/design.smk"
include: "rules/report.smk"
