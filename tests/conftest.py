"""Shared helpers: small scenes written as real YAML files and read by the real loader."""

import copy

import pytest
import yaml

from analysis import model as chain_model
from analysis import scene as scenes

BEAD_D = 4.76e-3

BASE = {
    "name": "test_chain",
    "description": "small test chain",
    "bead_diameter": BEAD_D,
    "chain": [{"material": "steel316", "count": 3}],
    "striker": {"material": "al2o3", "mass": 0.47e-3, "velocity": 0.3},
    "sensors": {"top": 1},
    "run": {"duration": 1.0e-4, "timestep": 1.0e-8, "output_interval": 1.0e-6},
}


@pytest.fixture
def make_scene(tmp_path):
    """make_scene(**top_level_keys) -> Scene, written to a YAML file and loaded."""
    counter = iter(range(10**6))

    def make(**changes):
        data = copy.deepcopy(BASE)
        for key, value in changes.items():
            if value is None:
                data.pop(key, None)
            else:
                data[key] = value
        data["name"] = f"scene_{next(counter)}"
        path = tmp_path / f"{data['name']}.yaml"
        path.write_text(yaml.safe_dump(data))
        return scenes.load(path)

    return make


@pytest.fixture
def make_model(make_scene):
    return lambda **changes: chain_model.build(make_scene(**changes))


def two_sphere_collision(make_model, striker_material, bead_material, striker_mass, bead_mass,
                         speed, timestep, duration, output_interval=None):
    """A sphere (the striker with a tip of the bead's radius) hitting one free bead."""
    return make_model(
        chain=[{"material": bead_material, "count": 1, "mass": bead_mass}],
        striker={"material": striker_material, "mass": striker_mass, "velocity": speed,
                 "tip_radius": BEAD_D / 2},
        run={"duration": duration, "timestep": timestep,
             "output_interval": output_interval or timestep},
    )
