"""--accept-inaccurate: a stable timestep beyond the accurate range runs (a convergence study
needs it), with the error model's predicted error among its warnings; an unstable one stays
refused in one line."""

import json
import subprocess
import sys

import pytest
import yaml

from analysis.measure import auto_timestep
from analysis.model import chain, limits
from analysis.paths import REPO, SCENES
from analysis.setup import scenes


@pytest.fixture
def scene(tmp_path):
    """The double container, sampled every 10 us so that 2 us (inaccurate: accurate to
    1.21 us, stable to 4.84 us) and 5 us (unstable) both divide the output interval."""
    data = yaml.safe_load((SCENES / "double_container_solitary.yaml").read_text())
    data["run"]["output_interval"] = 1e-5
    path = tmp_path / "double_container_solitary.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def simulate(scene, out, *extra):
    return subprocess.run([sys.executable, "-m", "analysis", "simulate", str(scene), "--out",
                           str(out), *extra], cwd=REPO, capture_output=True, text=True)


def test_an_inaccurate_timestep_runs_when_accepted_with_its_predicted_error(scene, tmp_path):
    model = chain.build(scenes.load(scene).with_run(timestep=2e-6))
    assert limits.accurate_timestep(model) < 2e-6 <= limits.stable_timestep(model)
    refused = simulate(scene, tmp_path / "refused", "--timestep", "2e-6")
    assert refused.returncode == 2 and "--accept-inaccurate" in refused.stderr
    assert not (tmp_path / "refused").exists()
    done = simulate(scene, tmp_path / "out", "--timestep", "2e-6", "--accept-inaccurate")
    assert done.returncode == 0, done.stderr
    warnings = json.loads((tmp_path / "out" / "summary.json").read_text())["warnings"]
    predicted = auto_timestep.timestep_error(model)["predicted_wall_peak_rel_error"]
    [line] = [w for w in warnings if "--accept-inaccurate" in w]
    assert f"outside the accurate range (accurate up to {limits.accurate_timestep(model):.3g} s)" in line
    assert f"wall-peak relative error of {predicted:.2g}" in line
    assert f"warning: {scene}: {line}" in done.stderr


@pytest.mark.parametrize("command", ["simulate", "run"])
def test_an_unstable_timestep_stays_refused(scene, tmp_path, command):
    out = tmp_path / "out"
    refused = subprocess.run([sys.executable, "-m", "analysis", command, str(scene), "--out",
                              str(out), "--timestep", "5e-6", "--accept-inaccurate"], cwd=REPO,
                             capture_output=True, text=True)
    assert refused.returncode == 2
    [line] = refused.stderr.strip().splitlines()
    assert line.startswith(f"error: {scene}: --timestep: timestep 5e-06 s is unstable"), line
    assert "; fix: " in line and "not an unstable one" in line
    assert not out.exists()
