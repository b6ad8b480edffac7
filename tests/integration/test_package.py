"""The installable package: the wheel carries the inputs, templates and py.typed, declares the
granular-containers command, and the package it installs finds its data from any folder."""

import configparser
import os
import subprocess
import sys
import zipfile

import pytest

from analysis import paths
from analysis.paths import REPO
from tests.unit.test_package import PYPROJECT


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    """The wheel `pip install .` would install, built from this checkout without the network
    (the build backend is pinned in envs/requirements.txt), and the checkout's top level
    before and after the build."""
    out = tmp_path_factory.mktemp("wheel")
    before = sorted(p.name for p in REPO.iterdir())
    # --no-build-isolation --no-index: hatchling comes from this environment, nothing is fetched
    done = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps",
                           "--no-build-isolation", "--no-index", "--wheel-dir", str(out),
                           str(REPO)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    after = sorted(p.name for p in REPO.iterdir())
    (path,) = out.glob("granular_containers-*.whl")
    return path, before, after


def tracked(folder: str) -> list[str]:
    listed = subprocess.run(["git", "-C", str(REPO), "ls-files", folder], capture_output=True,
                            text=True, check=True).stdout.split()
    assert listed, f"git lists no files under {folder}/"  # the test would check nothing
    return listed


def test_building_leaves_nothing_in_the_source_tree(wheel):
    _, before, after = wheel
    assert after == before  # no build/, no *.egg-info


@pytest.mark.parametrize("folder", ["inputs", "templates"])
def test_the_wheel_carries_every_input_and_template_inside_the_package(wheel, folder):
    names = set(zipfile.ZipFile(wheel[0]).namelist())
    missing = [f for f in tracked(folder) if f"analysis/{f}" not in names]
    assert not missing


def test_the_wheel_carries_py_typed_and_no_caches(wheel):
    names = zipfile.ZipFile(wheel[0]).namelist()
    assert "analysis/py.typed" in names
    assert not [n for n in names if "__pycache__" in n or n.endswith(".pyc")]


def test_the_wheel_declares_the_command_and_the_one_version(wheel):
    with zipfile.ZipFile(wheel[0]) as whl:
        info = next(n for n in whl.namelist() if n.endswith(".dist-info/entry_points.txt"))
        entry_points = configparser.ConfigParser()
        entry_points.read_string(whl.read(info).decode())
        meta = whl.read(info.replace("entry_points.txt", "METADATA")).decode()
    assert dict(entry_points["console_scripts"]) == {"granular-containers": "analysis.cli:main"}
    assert f"\nVersion: {PYPROJECT['project']['version']}\n" in meta


def test_the_installed_package_finds_its_data_from_another_folder(wheel, tmp_path):
    """The unpacked wheel stands for site-packages: run from elsewhere, the package reads its
    own schemas, materials, scenes and templates (rendering a LAMMPS input needs them all)."""
    site = tmp_path / "site"
    zipfile.ZipFile(wheel[0]).extractall(site)
    env = {**os.environ, "PYTHONPATH": str(site)}
    env.pop(paths.INPUTS_VARIABLE, None)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()

    def cli(*args):
        done = subprocess.run([sys.executable, "-m", "analysis", *map(str, args)], cwd=elsewhere,
                              env=env, capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return done.stdout

    where = subprocess.run([sys.executable, "-c", "from analysis import paths; "
                            "print(paths.INSTALLED, paths.INPUTS, paths.TEMPLATES)"],
                           cwd=elsewhere, env=env, capture_output=True, text=True, check=True)
    package = site / "analysis"
    assert where.stdout.split() == ["True", str(package / "inputs"), str(package / "templates")]
    assert cli("--version") == f"granular-containers {PYPROJECT['project']['version']}\n"
    cli("render", package / "inputs/scenes/double_container_solitary.yaml", "--out", "work")
    # the rendered input opens with a comment naming its template and scene (DESIGN, 7)
    assert "double_container_solitary" in (elsewhere / "work/in.lammps").read_text().split("\n")[0]
