"""The simulate command: its outputs, and one-line errors for bad scenes."""

import json

import pandas as pd
import pytest
import yaml

from analysis.paths import REPO
from tests.helpers import BASE, run_cli

SUMMARY_KEYS = {"scene", "wall_peak_N", "wall_peak_time_s", "engine", "timestep_s", "steps",
                "wall_clock_s"}


def test_simulate_writes_signals_and_summary(tmp_path):
    scene = REPO / "inputs/scenes/single_container_solitary.yaml"
    out = tmp_path / "out"
    result = run_cli("simulate", scene, "--engine", "reference", "--out", out,
                     "--duration", "1e-4")
    assert result.returncode == 0, result.stderr
    table = pd.read_csv(out / "signals.csv")
    assert {"time_s", "wall_N", "top_N", "soft_N", "bottom_N", "energy_total_J",
            "energy_ptfe_1_J"} <= set(table.columns)
    # Samples at 0, dt_out, ..., duration inclusive: 1e-4 / 5e-7 + 1.
    assert len(table) == 201
    assert table["time_s"].iloc[-1] == pytest.approx(1e-4, rel=1e-12)
    summary = json.loads((out / "summary.json").read_text())
    assert SUMMARY_KEYS <= set(summary)
    assert summary["scene"] == "single_container_solitary" and summary["steps"] == 2000  # dt 50 ns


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


@pytest.mark.lammps
def test_lammps_engine_from_the_command_line(tmp_path):
    scene = REPO / "inputs/scenes/double_container_solitary.yaml"
    out = tmp_path / "out"
    result = run_cli("simulate", scene, "--engine", "lammps", "--out", out, "--duration", "5e-5")
    assert result.returncode == 0, result.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["engine"] == "lammps" and summary["steps"] == 1000  # 5e-5 s at 50 ns
    assert (out / "run/in.lammps").exists() and (out / "run/log.lammps").exists()
    assert len(pd.read_csv(out / "signals.csv")) == 101  # 5e-5 / 5e-7 + 1 samples


def test_every_summary_and_comparison_says_where_it_came_from(tmp_path):
    """Provenance: code version, tool versions, the inputs' SHA-256, command line, UTC date."""
    import hashlib

    from analysis import paths, provenance
    scene = REPO / "inputs/scenes/single_container_solitary.yaml"
    result = run_cli("simulate", scene, "--out", tmp_path / "out", "--duration", "5e-5")
    assert result.returncode == 0, result.stderr
    record = json.loads((tmp_path / "out/summary.json").read_text())["provenance"]
    assert record["inputs"] == {str(scene): hashlib.sha256(scene.read_bytes()).hexdigest(),
                                str(paths.MATERIALS): provenance.sha256(paths.MATERIALS)}
    assert {"lammps", "numba", "numpy", "MDAnalysis", "snakemake"} <= set(record["versions"])
    assert all(record["versions"][t] for t in ("numba", "numpy", "MDAnalysis", "snakemake"))
    assert "git_commit" in record["code"] or "package_version" in record["code"]
    assert "simulate" in record["command"] and record["date_utc"].endswith("+00:00")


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


def test_auto_timestep_says_so_when_the_pulse_never_reaches_the_wall(tmp_path):
    scene = REPO / "inputs/scenes/hard/added_force_100N.yaml"  # 0.1 ms: the pulse is still high
    result = run_cli("simulate", scene, "--out", tmp_path / "o", "--timestep", "auto",
                     "--duration", "1e-4")
    assert result.returncode == 0, result.stderr
    summary = json.loads((tmp_path / "o/summary.json").read_text())
    assert not summary["verified"] and summary["wall_peak_N"] == 0.0
    assert any("does not reach the wall" in w for w in summary["warnings"])
