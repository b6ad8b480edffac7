"""The simulate command as a process refusing bad input: exit status 2 and one line (the
command running the engines is in tests/integration/test_cli.py)."""


import pytest
import yaml

from analysis.paths import REPO
from tests.helpers import BASE, run_cli


def _write(tmp_path, data):
    path = tmp_path / "test_chain.yaml"  # the file stem must be the scene's name
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize("change,key,words", [
    ({"colour": "red"}, "(top level)", "colour"),
    ({"chain": [{"material": "gold", "count": 2}]}, "chain[0].material", "unknown material"),
    ({"sensors": {"top": 9}}, "sensors.top", "not in the chain"),
    ({"run": {"duration": 1e-4, "timestep": 3e-8, "output_interval": 1e-6}},
     "run.output_interval", "whole number"),
    ({"striker": {"material": "al2o3", "mass": 1e-3}}, "striker", "exactly one"),
    ({"bead_diameter": -1.0}, "bead_diameter", "minimum"),
    ({"name": "other"}, "name", "differs from the file name"),
    ({"added_force": {"beads": [1], "force": -50.0}, "wall": {"material": "steel316"},
      "gravity": 9.81}, "added_force.force", "tension"),
])
def test_bad_scene_exits_2_with_one_line(tmp_path, change, key, words):
    path = _write(tmp_path, {**BASE, **change})
    out = tmp_path / "out"
    result = run_cli("simulate", path, "--out", out)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert str(path) in lines[0] and key in lines[0] and words in lines[0] and "fix:" in lines[0]
    assert not out.exists() or not any(out.iterdir())  # nothing half-written


def test_missing_scene_file(tmp_path):
    result = run_cli("simulate", tmp_path / "nope.yaml", "--out", tmp_path / "o")
    assert result.returncode == 2 and "cannot read" in result.stderr


def test_timestep_override_that_does_not_divide_the_output_interval(tmp_path):
    scene = REPO / "inputs/scenes/uniform_steel_solitary.yaml"
    result = run_cli("simulate", scene, "--out", tmp_path / "o", "--timestep", "3e-8")
    assert result.returncode == 2
    assert "--timestep" in result.stderr and "fix:" in result.stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("args,words", [
    (["--timestep", "banana"], "neither a time in s nor 'auto'"),
    (["--timestep", "auto", "--tolerance", "nan"], "--tolerance"),
    (["--tolerance", "1e-4"], "applies to --timestep auto only"),
    (["--signals-only", "--engine", "lammps"], "--signals-only"),
])
def test_new_run_options_refuse_misuse_in_one_line(tmp_path, args, words):
    scene = REPO / "inputs/scenes/double_container_solitary.yaml"
    result = run_cli("simulate", scene, "--out", tmp_path / "o", *args)
    assert result.returncode == 2 and words in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and "fix:" in result.stderr
    assert not (tmp_path / "o").exists()
