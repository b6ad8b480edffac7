# Hard case: the 63 g striker at 1 m/s on the double container (3.6x the paper's speed).
name: double_container_shock_1ms
description: Double container 8-5-6-5-8, 63 g Al2O3 rod at 1 m/s.
bead_diameter: 4.76e-3
chain:
  - {material: steel316, count: 8, mass: 0.45e-3}
  - {material: ptfe, count: 5, mass: 0.123e-3}
  - {material: steel316, count: 6, mass: 0.45e-3}
  - {material: ptfe, count: 5, mass: 0.123e-3}
  - {material: steel316, count: 8, mass: 0.45e-3}
striker: {material: al2o3, mass: 63.0e-3, velocity: 1.0}
wall: {material: steel316}
gravity: 9.81
sensors: {top: 4, soft_1: 11, soft_2: 22, bottom: 29}
run: {duration: 1.0e-3, timestep: 2.0e-8, output_interval: 1.0e-6}
