# The accuracy study (`snakemake accuracy`, part of the default run): what each timestep,
# output interval and integrator buys and costs, measured against a converged answer.
# Validated against inputs/schemas/accuracy.schema.json.

# Scenes (file stems of inputs/scenes/). A chaotic scene is studied up to its
# predictability horizon (computed by the study from a perturbed twin run): beyond it no
# timestep gives a reproducible trajectory.
scenes:
  - single_container_solitary
  - double_container_solitary
  - double_container_precompressed_solitary
  - double_container_shock

# The timestep sweep: a 1-2-5 ladder from the smallest timestep, until a run breaks down
# (non-finite numbers, or a wall-peak or energy error of 100 % or more) or the largest is
# reached. Each run samples its signals every `grid` seconds (or every step if the step is
# longer), so every run of the sweep shares the grid's sample times with the converged answer.
timesteps: {smallest: 1.0e-9, largest: 2.0e-5}
grid: 1.0e-6

# The runs of the timestep sweep: engine and integrator (analysis.engines.trajectory).
methods:
  - {engine: reference, integrator: verlet}
  - {engine: reference, integrator: yoshida4}
  - {engine: lammps, integrator: verlet}

# The adaptive integrator (DOP853 with contact events) is swept over its tolerance instead.
adaptive_tolerances: [1.0e-5, 1.0e-7, 1.0e-9, 1.0e-11]

# The converged answer: adaptive at this relative tolerance (checked against 10x it), and
# cross-checked against Richardson-extrapolated velocity Verlet from these two timesteps (s).
converged: {tolerance: 1.0e-13, richardson_timesteps: [2.0e-9, 1.0e-9]}

# The output-interval sweep, at a fixed timestep (s): the wall peak over the samples against
# the wall peak over every step.
output_intervals: {timestep: 1.0e-8, intervals: [1.0e-8, 1.0e-7, 5.0e-7, 2.0e-6, 5.0e-6, 2.0e-5]}

# Error targets marked on the figures, and for which the report gives the cheapest method.
targets: [1.0e-3, 1.0e-6]
