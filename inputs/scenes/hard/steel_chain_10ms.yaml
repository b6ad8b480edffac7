# Hard case: the uniform steel chain struck at 10 m/s by the light striker.
name: steel_chain_10ms
description: 32 steel beads on a steel wall, 0.47 g Al2O3 rod at 10 m/s.
bead_diameter: 4.76e-3
chain:
  - {material: steel316, count: 32, mass: 0.45e-3}
striker: {material: al2o3, mass: 0.47e-3, velocity: 10.0}
wall: {material: steel316}
gravity: 9.81
sensors: {top: 4, middle: 16, bottom: 29}
run: {duration: 5.0e-4, timestep: 5.0e-9, output_interval: 5.0e-7}
