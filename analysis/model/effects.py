"""Opt-in effects of a scene: each one carries its parameters, its reference force term and
the context of its LAMMPS block.

A scene names the effects it calls for; ``chain.build`` turns each into one of these units
and the ChainModel carries only those. The reference integrator evaluates only the terms of
the effects present, and the LAMMPS input (templates/effects/<kind>.lmp.j2) contains only
their blocks, each rendered with the effect's fields plus its ``lammps_context``.

The reference kernel has one term per *kind* of effect, and an effect says which it is:
- ``body_force``: a constant force on each body (N, positive up), e.g. gravity, the magnet;
  the kernel adds the sum of all of them (``body_force``); in LAMMPS a fix (ID ``fix`` of
  its context) whose global scalar is the force's potential energy;
- ``wall``: a Hertz contact between the bottom bead and a rigid plane at z = 0; the kernel
  evaluates it with the wall's stiffness.
A velocity-dependent term (contact damping) is the next kind to add: it needs its own term
in the kernel and its own LAMMPS block.
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from analysis.model import hertz

AtomId = Callable[[int], int]  # body index -> LAMMPS atom id


@dataclass(frozen=True)
class Gravity:
    """Uniform gravity g (m/s^2) pulling every body, striker included, downward (-z)."""

    acceleration: float
    kind = "body_force"
    template = "effects/gravity.lmp.j2"

    def body_force(self, mass: np.ndarray) -> np.ndarray:
        return -self.acceleration * mass

    def lammps_context(self, atom_id: AtomId) -> dict:
        return {"fix": "gravity"}  # fix gravity: its global scalar is the potential m g z


@dataclass(frozen=True)
class AddedForce:
    """A static downward force (N) on each listed bead, e.g. the paper's magnetic precompression.

    ``beads`` are bead numbers (1 = top), which are also the beads' body indices (body 0 is
    the striker)."""

    beads: tuple[int, ...]
    force: float
    kind = "body_force"
    template = "effects/added_force.lmp.j2"

    def body_force(self, mass: np.ndarray) -> np.ndarray:
        force = np.zeros_like(mass)
        force[list(self.beads)] = -self.force
        return force

    def lammps_context(self, atom_id: AtomId) -> dict:
        # fix addforce: its global scalar is the potential -(x . f) of the added forces
        return {"atom_ids": [atom_id(b) for b in self.beads], "fix": "added_force"}


@dataclass(frozen=True)
class Wall:
    """A rigid plane at z = 0 below the bottom bead (body ``body``), Hertz contact of
    stiffness k (N/m^1.5)."""

    material: str
    stiffness: float
    reduced_radius: float  # m, R* of the bead-wall contact (the bead radius)
    body: int              # body index of the bottom bead
    kind = "wall"
    template = "effects/wall.lmp.j2"

    def lammps_context(self, atom_id: AtomId) -> dict:
        # LAMMPS' wall/gran treats the wall as the bead's own material: with nu = 0 it uses
        # E* = E/2, so this E reproduces the model's k exactly, whatever the wall is made of.
        return {"atom_id": atom_id(self.body),
                "modulus": hertz.modulus_for(self.stiffness, self.reduced_radius)}


Effect = Gravity | AddedForce | Wall
