"""Figures: which scenes a figure across scenes shows (the scenes' own figures key), and the
paper's wall peaks they are set beside."""

import json

import pytest

from analysis.errors import InputError
from analysis.paper import claims
from analysis.paths import SCENES, SCHEMAS
from analysis.setup import scenes
from tests.helpers import scene_data, write_scene


def test_a_scene_lists_the_figures_across_scenes_it_appears_in(tmp_path):
    path = write_scene(tmp_path, scene_data(figures=["wall_forces", "soft_energy"]))
    assert scenes.load(path).figures == ("wall_forces", "soft_energy")
    assert scenes.load(write_scene(tmp_path, scene_data())).figures == ()  # omitted: none


def test_an_unknown_figure_is_one_line_naming_the_file_the_key_and_the_fix(tmp_path):
    path = write_scene(tmp_path, scene_data(figures=["wall_forces", "wall_force"]))
    with pytest.raises(InputError) as error:
        scenes.load(path)
    line = str(error.value)
    assert "\n" not in line
    assert line.startswith(f"{path}: figures[1]: 'wall_force' is not one of")
    assert line.endswith("fix: use one of soft_energy, wall_forces")


def test_the_schema_names_exactly_the_figures_the_code_draws():
    schema = json.loads((SCHEMAS / "scene.schema.json").read_text())
    assert schema["properties"]["figures"]["items"]["enum"] == ["soft_energy", "wall_forces"]


def test_figure_scenes_are_the_files_that_list_each_figure_in_file_order(tmp_path):
    files = [write_scene(tmp_path, scene_data(name=name, figures=listed))
             for name, listed in (("b", ["wall_forces"]), ("a", ["soft_energy", "wall_forces"]))]
    files.append(write_scene(tmp_path, scene_data(name="c")))  # lists none
    assert scenes.figure_scenes(files) == {"wall_forces": ["b", "a"], "soft_energy": ["a"]}
    assert scenes.figure_scenes(files[2:]) == {}


def test_the_paper_scenes_show_the_papers_figures():
    chosen = scenes.figure_scenes(sorted(SCENES.glob("*.yaml")))
    assert chosen == {
        "wall_forces": ["double_container_precompressed_solitary", "double_container_solitary",
                        "single_container_solitary", "uniform_steel_solitary"],
        "soft_energy": ["double_container_shock", "double_container_solitary",
                        "single_container_shock", "single_container_solitary"]}


def test_the_papers_wall_peaks_are_chained_from_its_ratio_claims():
    # Products of the paper's decimal ratios: equal up to round-off (1e-12 relative).
    numerical = claims.paper_wall_peaks("numerical")
    assert numerical == pytest.approx({"uniform_steel_solitary": 1.0,
                                       "single_container_solitary": 1 / 3.0,
                                       "double_container_solitary": 1 / (3.0 * 3.4)}, rel=1e-12)
    experimental = claims.paper_wall_peaks("experimental")
    assert experimental == pytest.approx({"uniform_steel_solitary": 1.0,
                                          "single_container_solitary": 1 / 5.0,
                                          "double_container_solitary": 1 / (5.0 * 2.4)},
                                         rel=1e-12)
    assert claims.paper_number("~20 N") == 20.0 and claims.paper_number("") is None
