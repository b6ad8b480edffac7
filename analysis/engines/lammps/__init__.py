"""The LAMMPS engine in three steps, one module each: render (ChainModel -> input and data
files), run (lmp in the work folder), dumps (dumps and log -> Trajectory); installation says
which LAMMPS runs and which syntax its version takes (render and run ask it). This file
imports none of them, so each pipeline step depends on its own module only; it holds the
names the rendered input and the dump reader share."""

from dataclasses import dataclass, replace

from analysis.errors import EngineError


def atom_id(body: int) -> int:
    """LAMMPS atom id of a body (ids start at 1)."""
    return body + 1


WALL_FIX = "wall"                 # ID of the fix wall/gran in the rendered input
WALL_COLUMN = f"f_{WALL_FIX}[4]"  # its per-atom contacts array, column 4: fz on the bead
# First word of the log line with the wall force's running maximum over every step
# (templates/effects/wall.lmp.j2): "<tag> <force N> at_step <step> step <step printed>".
WALL_MAX_TAG = "wall_force_max_N"


@dataclass(frozen=True)
class Series:
    """What a slim run writes (render, dumps): at each output step only the given bodies'
    z and vz, with the bottom bead always among them (its row carries the wall force), and
    the forces of the contacts between two of them, in the dumps' formats; every other
    body's and contact's series is NaN in the Trajectory read back. A consumer that reads a
    few series (the ensembles: analysis.studies.ensembles.study.series) runs LAMMPS without
    the cost of writing and reading all of them."""

    bodies: tuple[int, ...]  # sorted, the bottom bead included (written by __post_init__)
    n_bodies: int

    def __post_init__(self):
        chosen = sorted({int(b) for b in self.bodies} | {self.n_bodies - 1})
        if chosen[0] < 0 or chosen[-1] >= self.n_bodies:
            raise EngineError(f"a slim run writes bodies 0 to {self.n_bodies - 1}, not {chosen}")
        object.__setattr__(self, "bodies", tuple(chosen))

    @classmethod
    def whole(cls, n_bodies: int) -> "Series":
        """Every body and contact, in the slim dumps' formats: the full dumps' numbers (bit
        for bit) at a fraction of their cost to write and read, for a consumer that reads a
        run's series and nothing else of its dumps (the accuracy study's LAMMPS runs)."""
        return cls(tuple(range(n_bodies)), n_bodies)

    @property
    def contacts(self) -> tuple[int, ...]:
        """The contacts written: contact c joins bodies c and c + 1, both written."""
        kept = set(self.bodies)
        return tuple(b for b in self.bodies if b + 1 in kept)

    def keep(self, traj):
        """traj as a slim run of this series reads it back: the series not written NaN."""
        n, kept = self.n_bodies, self.bodies
        return replace(traj, position_m=spread(traj.position_m[:, kept], kept, n),
                       velocity_m_s=spread(traj.velocity_m_s[:, kept], kept, n),
                       contact_force_N=spread(traj.contact_force_N[:, self.contacts],
                                              self.contacts, n - 1))


def spread(values, columns, width: int):
    """(samples, width) array with values (samples, len(columns)) in columns, NaN elsewhere."""
    import numpy as np
    out = np.full((values.shape[0], width), np.nan)
    out[:, list(columns)] = values
    return out
