"""The Trajectory both engines produce, and from which every observable is computed."""

import zipfile
from dataclasses import dataclass, fields, replace

import numpy as np

ENGINES = ("reference", "lammps")  # the codes that produce a Trajectory
# The time integrators: velocity Verlet (both engines; LAMMPS' fix nve), the fourth-order
# symplectic triple-jump composition of it (reference), the adaptive DOP853 (reference).
INTEGRATORS = ("verlet", "yoshida4", "adaptive")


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
    # The largest wall force over every step (not only the samples), tracked inside the
    # engine's loop, and when: the wall peak does not depend on the output interval.
    wall_force_max_N: float
    wall_force_max_time_s: float
    integrator: str = "verlet"    # a name of INTEGRATORS

    def rows(self, index) -> "Trajectory":
        """The same run restricted to the samples index (a slice or an index array). The
        wall force's maximum stays the whole run's (it is not a property of the samples)."""
        return replace(self, time_s=self.time_s[index], position_m=self.position_m[index],
                       velocity_m_s=self.velocity_m_s[index],
                       contact_force_N=self.contact_force_N[index],
                       wall_force_N=self.wall_force_N[index])

    def save(self, path) -> None:
        """An .npz (np.load reads it) deflated at level 1: on a shock run's trajectory 0.18 s
        to write against 0.27 s for np.savez_compressed's level 6, for the same size (0.3 %)."""
        with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=1) as zf:
            for f in fields(self):
                with zf.open(f"{f.name}.npy", "w", force_zip64=True) as member:
                    np.lib.format.write_array(member, np.asarray(getattr(self, f.name)),
                                              allow_pickle=False)

    @classmethod
    def load(cls, path) -> "Trajectory":
        with np.load(path) as data:
            # Each stored array becomes the field's own type (0-d arrays -> str, float, int).
            return cls(**{f.name: data[f.name] if f.type is np.ndarray else f.type(data[f.name])
                          for f in fields(cls)})
