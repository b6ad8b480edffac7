"""Elastic materials of beads, striker and wall (inputs/materials.yaml)."""

from dataclasses import dataclass
from pathlib import Path

from analysis.paths import MATERIALS
from analysis.setup.schema import load_validated


@dataclass(frozen=True)
class Material:
    name: str
    density: float         # kg/m^3
    youngs_modulus: float  # Pa
    poisson_ratio: float
    source: str


def load_materials(path=MATERIALS) -> dict[str, Material]:
    data = load_validated(Path(path), "materials.schema.json")
    return {name: Material(name=name, **fields) for name, fields in data.items()}
