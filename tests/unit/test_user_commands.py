"""The commands a user runs first: a short top-level help, the pipeline's steps under
`step` (and still at the top level by their own names, hidden, as the rule files call them);
`plot`'s run folders (one engine or both) and its one-line refusals; the figures of one
engine alone."""

import json
import re
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from analysis import cli, paths, provenance
from analysis.engines import reference
from analysis.errors import InputError
from analysis.measure.results import RunFolders
from analysis.measure.runs import MemoryRuns
from analysis.paths import REPO
from analysis.plots import scene, style
from analysis.setup import scenes
from tests.helpers import scene_data, write_scene

USER_COMMANDS = ["run", "simulate", "plot", "calibrate", "calibrate-dissipation", "step"]
WALL = {"wall": {"material": "steel316"}, "gravity": 9.81}


def listed(help_text: str) -> list[str]:
    """The sub-command names a help lists (indented under its commands heading)."""
    return re.findall(r"^    (\S+)", help_text, re.M)


def test_the_top_level_help_lists_the_users_commands_and_the_step_group_only():
    help_text = cli.parser().format_help()
    assert listed(help_text) == USER_COMMANDS
    assert "SUPPRESS" not in help_text and "reference-run" not in help_text


def test_step_help_lists_every_step_and_no_users_command(capsys):
    top = cli.parser()
    with pytest.raises(SystemExit):
        cli.main([cli.STEP, "--help"])
    assert listed(capsys.readouterr().out) == list(top.steps)
    assert {"reference-run", "lammps-run", "report", "design-job", "accuracy"} <= set(top.steps)
    assert not set(top.steps) & set(USER_COMMANDS)


def test_every_step_the_rule_files_call_answers_to_its_own_name():
    """The Snakefile and rules/*.smk call `python -m analysis <step> ...`: each such name is a
    step, which main routes to `step <name>`."""
    called = {name for path in [REPO / "Snakefile", *sorted((REPO / "rules").glob("*.smk"))]
              for name in re.findall(r"python -m analysis ([a-z][a-z-]*)", path.read_text())}
    assert called and called <= set(cli.parser().steps)


@pytest.mark.parametrize("name", cli.parser().steps)
def test_a_step_by_its_own_name_is_that_step(name, capsys):
    with pytest.raises(SystemExit) as done:
        cli.main([name, "--help"])
    assert done.value.code == 0
    assert f"{cli.PROG} step {name} [-h]" in capsys.readouterr().out


def test_an_old_step_name_runs_the_step(tmp_path):
    out = tmp_path / "work"
    assert cli.main(["render", paths.scene_file("double_container_solitary"), "--out", out]) == 0
    assert (out / paths.LAMMPS_INPUT).is_file()


def test_an_unknown_command_names_the_users_commands_only(capsys):
    with pytest.raises(SystemExit) as done:
        cli.main(["nope"])
    assert done.value.code == 2
    error = capsys.readouterr().err
    assert len(error.strip().splitlines()) == 1 and "fix:" in error
    assert "'run'" in error and "reference-run" not in error


def test_run_refuses_a_bad_option_before_writing_anything(tmp_path, capsys):
    path = write_scene(tmp_path, scene_data(**WALL))
    out = tmp_path / "out"
    assert cli.main(["run", str(path), "--out", str(out), "--tolerance", "1e-4"]) == 2
    error = capsys.readouterr().err
    assert len(error.strip().splitlines()) == 1 and "--tolerance" in error and "fix:" in error
    assert not out.exists() and list(tmp_path.iterdir()) == [path]


def fake_run(folder, scene_path, engine="reference", horizon=None, end=1e-4) -> None:
    """A run folder as simulate writes it, but for the numbers: summary.json (with the
    provenance naming the scene) and a signals.csv of zeros."""
    folder.mkdir(parents=True)
    model = scenes.load(scene_path)
    summary = {"scene": model.name, "engine": engine,
               "provenance": provenance.record(scene_path, paths.MATERIALS)}
    if horizon is not None:
        summary["predictability_horizon_s"] = horizon
    paths.summary_in(folder).write_text(json.dumps(summary))
    columns = ["time_s", "wall_N", *(f"{s}_N" for s in model.sensors)]
    table = pd.DataFrame(0.0, index=range(11), columns=columns)
    table["time_s"] = np.linspace(0.0, end, 11)
    table.to_csv(paths.signals_in(folder), index=False)


def one_line(excinfo, *words) -> str:
    line = str(excinfo.value)
    assert "\n" not in line and "; fix: " in line and all(w in line for w in words), line
    return line


@pytest.mark.parametrize("make,words", [
    (lambda d: None, ["no such folder"]),
    (lambda d: d.write_text("x"), ["is a file"]),
    (lambda d: d.mkdir(), ["summary.json", "not a run folder"]),
    (lambda d: (d.mkdir(), (d / "summary.json").write_text("{")), ["cannot be read as JSON"]),
    (lambda d: (d.mkdir(), (d / "summary.json").write_text("[]")), ["names no scene"]),
])
def test_a_folder_that_is_not_a_run_folder_is_one_line(tmp_path, make, words):
    folder = tmp_path / "folder"
    make(folder)
    with pytest.raises(InputError) as error:
        RunFolders(folder)
    assert one_line(error, *words).startswith(str(folder))


def test_the_scene_is_the_one_the_run_was_made_from(tmp_path):
    path = write_scene(tmp_path, scene_data(**WALL))
    fake_run(tmp_path / "solo", path)
    assert RunFolders(tmp_path / "solo").scene_path == path
    # moved: the provenance names a file that is gone, --scene names where it went
    moved = tmp_path / "moved"
    moved.mkdir()
    path.rename(moved / path.name)
    with pytest.raises(InputError) as error:
        RunFolders(tmp_path / "solo")
    one_line(error, "provenance.inputs", "gone", "--scene")
    assert RunFolders(tmp_path / "solo", moved / path.name).scene == "test_chain"
    # another scene, or the same file changed since the run: refused
    other = write_scene(tmp_path, scene_data(name="other", **WALL))
    with pytest.raises(InputError) as error:
        RunFolders(tmp_path / "solo", other)
    one_line(error, "name", "test_chain")
    edited = moved / path.name
    edited.write_text(edited.read_text() + "# edited\n")
    with pytest.raises(InputError) as error:
        RunFolders(tmp_path / "solo", edited)
    one_line(error, "has changed since the run")


def test_a_run_folder_has_the_engines_it_holds_and_the_horizon_its_runs_record(tmp_path):
    path = write_scene(tmp_path, scene_data(**WALL))
    fake_run(tmp_path / "solo", path, "lammps", horizon=1e-4)  # never departs: predictable
    solo = RunFolders(tmp_path / "solo")
    assert solo.engines("test_chain") == ["lammps"] and solo.horizon() is None
    assert solo.space_time_engine() is None  # no trajectory.h5md
    for engine in ("lammps", "reference"):  # the run command's layout
        fake_run(tmp_path / "both" / engine, path, engine, horizon=4e-5)
    both = RunFolders(tmp_path / "both")
    assert both.engines("test_chain") == ["reference", "lammps"] and both.horizon() == 4e-5


def test_one_engine_is_drawn_alone_in_a_plain_line_named_in_the_legend(make_model, tmp_path):
    assert style.engine_styles(["reference", "lammps"]) is style.ENGINE_STYLE
    assert style.engine_styles(["lammps"]) == {"lammps": style.SOLO_STYLE["lammps"]}
    model = make_model(chain=[{"material": "steel316", "count": 2},
                              {"material": "ptfe", "count": 2}], sensors={"top": 1}, **WALL)
    runs = MemoryRuns()
    runs.add(model, replace(reference.simulate(model), engine="lammps"))
    assert runs.engines(model.scene.name) == ["lammps"]
    drawn = scene.scene_figures(runs, model.scene.name, tmp_path, space_time_engine="lammps")
    assert [p.name for p in drawn] == ["forces.png", "space_time.png"]
    assert all(p.stat().st_size > 10_000 for p in drawn)
