# Hard case: the precompressed double container for 20 ms (the striker falls back and strikes again).
name: double_container_precompressed_20ms
description: Double container 8-5-6-5-8, 2.38 N on the top bead, 0.47 g rod, 20 ms.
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
added_force: {beads: [1], force: 2.38}
sensors: {top: 4, soft_1: 11, soft_2: 22, bottom: 29}
run: {duration: 2.0e-2, timestep: 5.0e-8, output_interval: 5.0e-6}
