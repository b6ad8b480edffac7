"""Fixtures: scenes written as real YAML files and read by the real loader."""

import itertools

import pytest

from analysis.model import chain
from analysis.setup import scenes
from tests.helpers import scene_data, write_scene


@pytest.fixture
def make_scene(tmp_path):
    """make_scene(**top_level_keys) -> Scene, written to a YAML file and loaded."""
    counter = itertools.count()

    def make(**changes):
        data = scene_data(**changes)
        data["name"] = f"scene_{next(counter)}"
        return scenes.load(write_scene(tmp_path, data))

    return make


@pytest.fixture
def make_model(make_scene):
    return lambda **changes: chain.build(make_scene(**changes))
