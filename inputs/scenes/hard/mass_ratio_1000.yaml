# Hard case: neighbours 1000:1 in mass (steel beads of 0.45 g and 0.45 mg, same size and stiffness).
name: mass_ratio_1000
description: Steel chain alternating 0.45 g and 0.45 mg beads, 0.47 g rod at 0.28 m/s.
bead_diameter: 4.76e-3
chain:
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: steel316, count: 1, mass: 0.45e-6}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: steel316, count: 1, mass: 0.45e-6}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: steel316, count: 1, mass: 0.45e-6}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: steel316, count: 1, mass: 0.45e-6}
  - {material: steel316, count: 1, mass: 0.45e-3}
striker: {material: al2o3, mass: 0.47e-3, velocity: 0.28}
wall: {material: steel316}
gravity: 9.81
sensors: {top: 1, light: 2, bottom: 9}
run: {duration: 5.0e-4, timestep: 1.0e-9, output_interval: 1.0e-7}
