"""A scene the design search wrote runs through the command line at its recommended timestep
(the search itself: tests/unit/test_design.py)."""

import json
import subprocess
import sys

import pytest


@pytest.mark.slow
def test_the_written_scene_runs_through_the_command_line(tiny_design, tmp_path):
    _, search, out, _ = tiny_design
    path = out / "scenes" / "design_solitary_01.yaml"
    done = subprocess.run([sys.executable, "-m", "analysis", "simulate", str(path), "--out",
                           str(tmp_path / "run")], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["timestep_s"] == search["loadings"]["solitary"]["scenes"][
        "design_solitary_01"]["timestep"]["used_timestep_s"]
