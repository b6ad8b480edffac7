name: double_container_precompressed_solitary
description: >-
  Double granular container 8-5-6-5-8 with the 2.38 N magnetic precompression on the top bead (Fig. 2c).
  Struck by the 0.47 g Al2O3 rod (solitary-wave loading).
bead_diameter: 4.76e-3
chain:                    # top to bottom
  - {material: steel316, count: 8, mass: 0.45e-3}
  - {material: ptfe, count: 5, mass: 0.123e-3}
  - {material: steel316, count: 6, mass: 0.45e-3}
  - {material: ptfe, count: 5, mass: 0.123e-3}
  - {material: steel316, count: 8, mass: 0.45e-3}
# The paper does not give the drop height of the 0.47 g striker. It was calibrated once so
# that the uniform steel chain's largest wall force rise is the paper's numerical 20 N:
#   python -m analysis calibrate inputs/scenes/uniform_steel_solitary.yaml --target-wall-peak 20
# (prints drop_height: 0.00398991; the rise over every step, not over the output samples).
# Every scene, shock ones included, uses this height.
striker: {material: al2o3, mass: 0.47e-3, drop_height: 0.00399}   # flat-ended rod
wall: {material: steel316}
gravity: 9.81
# The paper's magnetically induced, non-contact compressive force on the top bead.
added_force: {beads: [1], force: 2.38}
# Sensors: bead 4 in the top steel, where the solitary wave has formed (it spans ~5 beads);
# bead 11 in the middle of the first PTFE section (beads 9-13); bead 22 in the middle of
# the second (beads 20-24); bead 29, four beads above the wall, in the bottom steel.
sensors: {top: 4, soft_1: 11, soft_2: 22, bottom: 29}
# The figures across scenes that show this scene (analysis.paper.figures).
figures: [wall_forces]
# Timestep: `simulate --timestep auto --tolerance 1e-6` gives 1.28e-8 s (0.5 us / 39), the
# accuracy study's error model checked on this scene by runs at half of it (the report's
# accuracy section); 1.25e-8 s is the
# largest round whole fraction of the output interval below it.
run: {duration: 2.0e-3, timestep: 1.25e-8, output_interval: 5.0e-7}
