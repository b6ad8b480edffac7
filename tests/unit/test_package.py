"""The package without building it: a missing inputs folder is one line naming the variable,
every declared dependency is pinned, and the version is stated once (the wheel:
tests/integration/test_package.py)."""

import os
import re
import subprocess
import sys
import tomllib

from analysis import paths, provenance
from analysis.paths import REPO

PYPROJECT = tomllib.loads((REPO / "pyproject.toml").read_text())


def test_a_missing_inputs_folder_is_one_line_naming_the_variable(tmp_path):
    env = {**os.environ, paths.INPUTS_VARIABLE: str(tmp_path / "nowhere")}
    done = subprocess.run([sys.executable, "-m", "analysis", "simulate",
                           paths.scene_file("double_container_solitary"), "--out", tmp_path / "o"],
                          cwd=REPO, env=env, capture_output=True, text=True)
    assert done.returncode == 2
    assert re.fullmatch(rf"error: .*nowhere: {paths.INPUTS_VARIABLE}: .*; fix: .*\n", done.stderr)
    assert not (tmp_path / "o").exists()


def test_every_declared_dependency_is_pinned_in_the_requirements():
    pinned = {re.split(r"[=<>\[ ]", line)[0].lower().replace("_", "-")
              for line in (REPO / "envs/requirements.txt").read_text().splitlines()
              if line and not line.startswith("#")}
    declared = {re.split(r"[=<>\[ ]", d)[0].lower().replace("_", "-")
                for d in PYPROJECT["project"]["dependencies"]
                + PYPROJECT["build-system"]["requires"]}
    assert declared - pinned == set()  # pins only: the versions tested together


def test_the_version_is_stated_once():
    """pyproject.toml holds it; the code reads it, CITATION.cff must agree."""
    version = PYPROJECT["project"]["version"]
    assert provenance.package_version() == version
    assert re.search(r"^version: (\S+)$", (REPO / "CITATION.cff").read_text(), re.M)[1] == version
