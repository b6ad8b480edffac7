"""Granular containers: scenes, chain model, reference integrator, LAMMPS engine, analysis."""
