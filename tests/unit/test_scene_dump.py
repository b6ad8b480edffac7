"""The one scene writer (analysis.setup.scenes.dump): a scene written and read back is the
same scene, every key kept (dissipation and figures included), for every paper scene and for
dissipation pairs."""

from dataclasses import replace

import pytest

from analysis.paths import SCENES
from analysis.setup import scenes
from tests.helpers import scene_data, write_scene


def round_trip(scene, folder):
    path = folder / f"{scene.name}.yaml"
    path.write_text(scenes.dump(scene))
    return replace(scenes.load(path), path=scene.path)


@pytest.mark.parametrize("path", sorted(SCENES.glob("*.yaml")), ids=lambda p: p.stem)
def test_every_paper_scene_reads_back_as_itself(path, tmp_path):
    scene = scenes.load(path)
    assert round_trip(scene, tmp_path) == scene


def test_dissipation_pairs_and_figures_are_kept(tmp_path):
    data = scene_data(figures=["wall_forces"],
                      dissipation={"law": "viscoelastic", "coefficient": 1e8,
                                   "pairs": {"ptfe-ptfe": 2e8, "wall-steel316": 3e8}})
    scene = scenes.load(write_scene(tmp_path, data))
    (tmp_path / "again").mkdir()
    again = round_trip(scene, tmp_path / "again")
    assert again == scene
    assert again.dissipation.eta("ptfe", "ptfe") == 2e8
    assert again.dissipation.eta("wall", "steel316") == 3e8
    assert again.figures == ("wall_forces",)
