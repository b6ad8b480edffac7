"""The simulate command as a process running the engines: the reference run's signals, summary
and provenance, --timestep auto, and the LAMMPS engine (its one-line refusals of bad input
are in tests/unit/test_cli.py)."""

import hashlib
import json

import pandas as pd
import pytest

from analysis import paths, provenance
from analysis.paths import REPO
from tests.helpers import run_cli

SUMMARY_KEYS = {"scene", "wall_peak_N", "wall_peak_time_s", "engine", "timestep_s", "steps",
                "wall_clock_s"}
SCENE = REPO / "inputs/scenes/single_container_solitary.yaml"


@pytest.fixture(scope="module")
def reference_run(tmp_path_factory):
    """`simulate` of a paper scene in the reference for 0.1 ms: its --out folder."""
    out = tmp_path_factory.mktemp("simulate") / "out"
    result = run_cli("simulate", SCENE, "--engine", "reference", "--out", out, "--duration", "1e-4")
    assert result.returncode == 0, result.stderr
    return out


@pytest.mark.slow
def test_simulate_writes_signals_and_summary(reference_run):
    table = pd.read_csv(reference_run / "signals.csv")
    assert {"time_s", "wall_N", "top_N", "soft_N", "bottom_N", "energy_total_J",
            "energy_ptfe_1_J"} <= set(table.columns)
    # Samples at 0, dt_out, ..., duration inclusive: 1e-4 / 5e-7 + 1.
    assert len(table) == 201
    assert table["time_s"].iloc[-1] == pytest.approx(1e-4, rel=1e-12)
    summary = json.loads((reference_run / "summary.json").read_text())
    assert SUMMARY_KEYS <= set(summary)
    assert summary["scene"] == "single_container_solitary" and summary["steps"] == 2000  # dt 50 ns


@pytest.mark.slow
def test_every_summary_and_comparison_says_where_it_came_from(reference_run):
    """Provenance: code version, tool versions, the inputs' SHA-256, command line, UTC date."""
    record = json.loads((reference_run / "summary.json").read_text())["provenance"]
    assert record["inputs"] == {str(SCENE): hashlib.sha256(SCENE.read_bytes()).hexdigest(),
                                str(paths.MATERIALS): provenance.sha256(paths.MATERIALS)}
    assert {"lammps", "numba", "numpy", "MDAnalysis", "snakemake"} <= set(record["versions"])
    assert all(record["versions"][t] for t in ("numba", "numpy", "MDAnalysis", "snakemake"))
    assert "git_commit" in record["code"] or "package_version" in record["code"]
    assert "simulate" in record["command"] and record["date_utc"].endswith("+00:00")


@pytest.mark.slow
def test_auto_timestep_says_so_when_the_pulse_never_reaches_the_wall(tmp_path):
    scene = REPO / "inputs/scenes/hard/added_force_100N.yaml"  # 0.1 ms: the pulse is still high
    result = run_cli("simulate", scene, "--out", tmp_path / "o", "--timestep", "auto",
                     "--duration", "1e-4")
    assert result.returncode == 0, result.stderr
    summary = json.loads((tmp_path / "o/summary.json").read_text())
    assert not summary["verified"] and summary["wall_peak_N"] == 0.0
    assert any("does not reach the wall" in w for w in summary["warnings"])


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
