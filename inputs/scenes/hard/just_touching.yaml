# Hard case: beads just touching (no gravity, no added force, no static load): a sonic vacuum.
name: just_touching
description: 16 steel beads just touching, no gravity, no added force, free bottom end.
bead_diameter: 4.76e-3
chain:
  - {material: steel316, count: 16, mass: 0.45e-3}
striker: {material: al2o3, mass: 0.47e-3, velocity: 0.28}
sensors: {top: 2, bottom: 16}
run: {duration: 5.0e-4, timestep: 1.0e-8, output_interval: 5.0e-7}
