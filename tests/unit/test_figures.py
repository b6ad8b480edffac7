"""Figures: which scenes a figure across scenes shows (the scenes' own figures key), the
paper's wall peaks they are set beside, and the stacks' offsets, scale bars and zoom."""

import json
from dataclasses import replace

import numpy as np
import pytest

from analysis.engines import reference
from analysis.errors import InputError
from analysis.measure.runs import MemoryRuns
from analysis.paper import claims, figures
from analysis.paths import SCENES, SCHEMAS
from analysis.plots import scene, style
from analysis.setup import scenes
from tests.helpers import scene_data, write_scene

CONTAINER = [{"material": "steel316", "count": 2}, {"material": "ptfe", "count": 2},
             {"material": "steel316", "count": 2}]
WALL = {"wall": {"material": "steel316"}, "gravity": 9.81}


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
    assert line.endswith("fix: use one of dissipation, soft_energy, wall_forces")


def test_the_schema_names_exactly_the_figures_the_code_draws():
    schema = json.loads((SCHEMAS / "scene.schema.json").read_text())
    assert schema["properties"]["figures"]["items"]["enum"] == sorted(figures.SUMMARY_FIGURES)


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
                        "single_container_shock", "single_container_solitary"],
        # each elastic container beside its damped variant
        "dissipation": ["double_container_solitary", "double_container_solitary_damped",
                        "single_container_solitary", "single_container_solitary_damped"]}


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


@pytest.mark.parametrize("rises,dips", [([7.5, 1.0, 2.2], [0.1, 0.1, 0.1]),
                                        ([47.0, 18.6, 37.6], [0.0, 2.4, 0.0]),
                                        ([0.3, 0.03], [0.0, 0.0])])
def test_stack_offsets_are_round_keep_curves_apart_and_carry_a_round_scale_bar(rises, dips):
    curves = [np.array([0.0, r, -d]) for r, d in zip(rises, dips, strict=True)]
    bar, spacing = scene.stack_spacing(curves)
    needed = max(rises[1:]) + max(dips[:-1])  # the top curve alone may rise past its gap
    # 10 % headroom plus at most a third for rounding up to a whole number of round units
    assert needed < spacing <= 1.1 * 4 / 3 * needed
    digits = 1 - int(np.floor(np.log10(spacing)))
    assert round(spacing, digits) == spacing  # two significant digits at most
    assert style.round_down(bar) == bar and spacing / 5 < bar <= spacing / 2


def test_the_zoom_ends_at_the_horizon_or_when_the_signals_fall_quiet():
    t = np.linspace(0.0, 10e-3, 10001)
    busy = np.sin(t * 1e4)
    quiet_after_2ms = np.where(t < 2e-3, busy, 0.0)
    assert scene.zoom_end(t, [busy], horizon=2.5e-3) == 2.5e-3
    # the last loud sample is within a sample (1 µs) of where the signal stops
    assert scene.zoom_end(t, [quiet_after_2ms], horizon=None) == pytest.approx(2e-3, abs=2e-6)
    assert scene.zoom_end(t, [quiet_after_2ms], horizon=4e-3) == pytest.approx(2e-3, abs=2e-6)
    assert scene.zoom_end(t, [busy], horizon=None) is None  # busy to the end: no zoom
    assert scene.zoom_end(t, [busy], horizon=9e-3) is None  # horizon near the end: no zoom


def test_every_figure_draws_any_scenes_it_is_given(make_model, tmp_path):
    """The figures take their scenes as data: two made-up containers, no paper values."""
    runs = MemoryRuns()
    for striker_mass in (0.47e-3, 63e-3):
        model = make_model(chain=CONTAINER, sensors={"top": 1, "soft": 3}, **WALL,
                           striker={"material": "al2o3", "mass": striker_mass, "velocity": 0.3})
        traj = reference.simulate(model)
        runs.add(model, traj)
        runs.add(model, replace(traj, engine="lammps"))
    names = list(runs.models)
    made = [*scene.force_stack(runs, names[0], tmp_path / "forces", horizon=5e-5),
            *scene.space_time(runs, names[0], tmp_path / "space_time"),
            *figures.summary_figure(runs, "wall_forces", tmp_path / "wall_forces", names),
            *figures.summary_figure(runs, "soft_energy", tmp_path / "soft_energy", names)]
    assert len(made) == 6  # two scene PNGs, two summary figures in PNG and PDF
    assert all(path.stat().st_size > 10_000 for path in made)


def test_a_figure_no_scene_lists_is_a_one_line_error(tmp_path):
    write_scene(tmp_path, scene_data())
    with pytest.raises(InputError, match=r"figures: no scene file lists the figure wall_forces; "
                                         r"fix: add wall_forces"):
        figures.summary_figure(MemoryRuns(), "wall_forces", tmp_path / "x", scenes_dir=tmp_path)
