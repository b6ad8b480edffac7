"""Realisations of a scene: its striker's impact speed and bead masses drawn, as an
experiment's vary (inputs/studies/ensembles.yaml gives the spreads and the seed).

- the striker's impact speed, scaled by 1 + s N(0, 1) (one draw per realisation, shared by
  all its scenes: one drop, different chains);
- each bead's mass, scaled by 1 + m_material N(0, 1) (drawn per bead and scene; the rest
  state is that of the drawn masses).

Realisation i is the same in both engines (same draws), and the same wherever it is drawn.
"""

import zlib

import numpy as np

from analysis.model import chain
from analysis.setup import scenes as scene_files


def draw(scene, realisation: int, config: dict, stream: str | None = None) -> chain.ChainModel:
    """The model of one realisation of a scene: its striker's speed and bead masses drawn
    (module docstring), reproducibly from (seed, realisation) and the scene's name, or the
    stream given (so that scenes of different names can share their bead-mass draws)."""
    seed = config["seed"]
    speed = np.random.default_rng([seed, realisation])
    factor = 1.0 + config["striker_speed_spread"] * speed.standard_normal()
    masses = np.random.default_rng([seed, realisation, zlib.crc32((stream or scene.name).encode())])
    spread = np.array([config["bead_mass_spread"].get(s.material.name, 0.0)
                       for s in scene.chain for _ in range(s.count)])
    factors = 1.0 + spread * masses.standard_normal(spread.size)
    return chain.build(scene_files.with_striker_speed_scaled(scene, factor), factors)
