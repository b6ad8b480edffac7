"""Opt-in effects of a scene: each one knows its reference force term and its LAMMPS block.

A scene names the effects it calls for; ``model.build`` turns each into one of these units
and the ChainModel carries only those. The reference integrator evaluates only the terms of
the effects present, and the LAMMPS template (templates/effects/<kind>.lmp.j2) renders only
their blocks.

Two kinds of reference term exist:
- ``body_force``: a constant force on each body (N, positive up), e.g. gravity, the magnet;
- ``wall``: a Hertz contact between the bottom bead and a rigid plane at z = 0.
A velocity-dependent term (contact damping) is the next kind to add: it needs its own
``reference term`` in the integrator and its own LAMMPS block.
"""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Gravity:
    """Uniform gravity g (m/s^2) pulling every body, striker included, downward (-z)."""

    acceleration: float
    kind = "body_force"
    template = "effects/gravity.lmp.j2"

    def body_force(self, mass: np.ndarray) -> np.ndarray:
        return -self.acceleration * mass


@dataclass(frozen=True)
class AddedForce:
    """A static downward force (N) on each listed bead, e.g. the paper's magnetic precompression.

    ``bodies`` are body indices (0 = striker, bead b is body b)."""

    bodies: tuple[int, ...]
    force: float
    kind = "body_force"
    template = "effects/added_force.lmp.j2"

    def body_force(self, mass: np.ndarray) -> np.ndarray:
        force = np.zeros_like(mass)
        force[list(self.bodies)] = -self.force
        return force


@dataclass(frozen=True)
class Wall:
    """A rigid plane at z = 0 below the bottom bead, Hertz contact of stiffness k (N/m^1.5)."""

    material: str
    stiffness: float
    reduced_radius: float  # m, R* of the bead-wall contact (the bead radius)
    kind = "wall"
    template = "effects/wall.lmp.j2"


Effect = Gravity | AddedForce | Wall
