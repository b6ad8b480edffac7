"""The Trajectory both engines produce, and from which every observable is computed."""

from dataclasses import dataclass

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
            np.savez_compressed(fh, engine=self.engine, time_s=self.time_s,
                                position_m=self.position_m, velocity_m_s=self.velocity_m_s,
                                contact_force_N=self.contact_force_N,
                                wall_force_N=self.wall_force_N, timestep_s=self.timestep_s,
                                steps=self.steps, wall_clock_s=self.wall_clock_s)

    @classmethod
    def load(cls, path) -> "Trajectory":
        with np.load(path) as data:
            return cls(engine=str(data["engine"]), time_s=data["time_s"],
                       position_m=data["position_m"], velocity_m_s=data["velocity_m_s"],
                       contact_force_N=data["contact_force_N"], wall_force_N=data["wall_force_N"],
                       timestep_s=float(data["timestep_s"]), steps=int(data["steps"]),
                       wall_clock_s=float(data["wall_clock_s"]))
