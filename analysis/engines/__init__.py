"""The two codes that turn a ChainModel into a Trajectory: the reference integrator and LAMMPS."""
