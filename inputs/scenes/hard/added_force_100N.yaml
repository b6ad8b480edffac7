# Hard case: 100 N on the top bead (40x the paper's magnet): a strongly precompressed chain.
name: added_force_100N
description: Double container 8-5-6-5-8, 100 N on the top bead, 0.47 g rod.
bead_diameter: 4.76e-3
chain:
  - {material: steel316, count: 8, mass: 0.45e-3}
  - {material: ptfe, count: 5, mass: 0.123e-3}
  - {material: steel316, count: 6, mass: 0.45e-3}
  - {material: ptfe, count: 5, mass: 0.123e-3}
  - {material: steel316, count: 8, mass: 0.45e-3}
striker: {material: al2o3, mass: 0.47e-3, drop_height: 0.00399}
wall: {material: steel316}
gravity: 9.81
added_force: {beads: [1], force: 100.0}
sensors: {top: 4, soft_1: 11, soft_2: 22, bottom: 29}
run: {duration: 1.0e-3, timestep: 1.0e-8, output_interval: 5.0e-7}
