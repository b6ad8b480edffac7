"""Elastic materials of beads, striker and wall (inputs/materials.yaml)."""

from dataclasses import dataclass
from pathlib import Path

from analysis.inputs import REPO, load_validated

DEFAULT_MATERIALS = REPO / "inputs" / "materials.yaml"


@dataclass(frozen=True)
class Material:
    name: str
    density: float         # kg/m^3
    youngs_modulus: float  # Pa
    poisson_ratio: float
    source: str


def load_materials(path=DEFAULT_MATERIALS) -> dict[str, Material]:
    data = load_validated(Path(path), "materials.schema.json")
    return {name: Material(name=name, **fields) for name, fields in data.items()}
