"""The engines: the reference integrator (fixed-step and adaptive, one chain or a batch),
LAMMPS (render, run, read), the Trajectory both produce, and what a run will cost."""

ENGINES = ("reference", "lammps")  # the codes that produce a Trajectory
# The time integrators: velocity Verlet (both engines; LAMMPS' fix nve), the fourth-order
# symplectic triple-jump composition of it (reference), the adaptive DOP853 (reference).
INTEGRATORS = ("verlet", "yoshida4", "adaptive")
