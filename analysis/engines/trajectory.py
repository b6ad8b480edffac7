"""The Trajectory both engines produce, and from which every observable is computed."""

from dataclasses import dataclass, fields

import numpy as np

ENGINES = ("reference", "lammps")  # the codes that produce a Trajectory


@dataclass(frozen=True, eq=False)
class Trajectory:
    """Samples at t = 0, dt_out, 2 dt_out, ..., duration (body 0 = striker, body b = bead b).

    Contact c joins body c and body c+1; its force is compressive-positive (contacts carry
    no tension). ``wall_force_N`` is the force the bottom bead exerts on the wall, zeros when
    the scene has no wall."""

    engine: str
    time_s: np.ndarray            # (n_samples,)
    position_m: np.ndarray        # (n_samples, n_bodies) z of the centres
    velocity_m_s: np.ndarray      # (n_samples, n_bodies) vz
    contact_force_N: np.ndarray   # (n_samples, n_contacts)
    wall_force_N: np.ndarray      # (n_samples,)
    timestep_s: float
    steps: int
    wall_clock_s: float           # s integrating: the compiled loop (reference), Loop time (LAMMPS)

    def save(self, path) -> None:
        with open(path, "wb") as fh:  # a file object: numpy would append .npz to a bare name
            np.savez_compressed(fh, **{f.name: getattr(self, f.name) for f in fields(self)})

    @classmethod
    def load(cls, path) -> "Trajectory":
        with np.load(path) as data:
            # Each stored array becomes the field's own type (0-d arrays -> str, float, int).
            return cls(**{f.name: data[f.name] if f.type is np.ndarray else f.type(data[f.name])
                          for f in fields(cls)})
