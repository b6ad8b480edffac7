# Hard case: an all-PTFE chain struck at 3 m/s by the light striker.
name: ptfe_chain_3ms
description: 32 PTFE beads on a steel wall, 0.47 g Al2O3 rod at 3 m/s.
bead_diameter: 4.76e-3
chain:
  - {material: ptfe, count: 32, mass: 0.123e-3}
striker: {material: al2o3, mass: 0.47e-3, velocity: 3.0}
wall: {material: steel316}
gravity: 9.81
sensors: {top: 4, middle: 16, bottom: 29}
run: {duration: 2.0e-3, timestep: 2.0e-8, output_interval: 1.0e-6}
