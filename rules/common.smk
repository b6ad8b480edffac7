# Shared by the rules: the figures to make, the environment, a scene's file, captions.

import shlex

from analysis.captions import caption as figure_caption
from analysis.engines import ENGINES
from analysis.pipeline.dependencies import module_files, step_files
from analysis.plots.captions import SCENE_FIGURES, scene_caption
from analysis.setup.scenes import load as load_scene

# The LAMMPS command of the configuration (lammps.command), passed as --lmp-config to every
# step that runs LAMMPS but the cost benchmark (which times the wheel's): --lmp and
# GRANULAR_CONTAINERS_LMP take precedence over it in the step
# (analysis.engines.lammps.installation). A changed command changes the rules' params, so
# Snakemake reruns their jobs; a changed environment variable does not.
LMP_CONFIG = config.get("lammps", {}).get("command")
LMP = f"--lmp-config {shlex.quote(LMP_CONFIG)}" if LMP_CONFIG else ""

# A figure across scenes is made when a selected scene lists it.
SUMMARY_PNGS = [str(paths.summary_figure(R, name, "png")) for name in FIGURE_SCENES]
SCENE_PNGS = [
    str(paths.scene_figure(R, scene, name, "png"))
    for scene in SCENES
    for name in SCENE_FIGURES
]
# Paths of conda: and caption= are relative to the rule file that names them (rules/).
ENV = "../envs/pipeline.yaml"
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


def caption(figure):
    """A figure's caption file (templates/captions/), for its entry in the HTML report."""
    return str(Path("..") / paths.caption(figure).relative_to(paths.REPO))


def scene_captions(wildcards):
    """Each of the scene's figures' caption, written from its scene file."""
    scene = load_scene(scene_input(wildcards))
    return {name: scene_caption(scene, name) for name in SCENE_FIGURES}
