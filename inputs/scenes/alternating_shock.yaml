name: alternating_shock
description: >-
  One-by-one alternating steel/PTFE chain of 32 beads (16 + 16, steel on top, PTFE on the wall).
  Struck by the 63 g Al2O3 rod (shock loading).
bead_diameter: 4.76e-3
chain:                    # top to bottom
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: ptfe, count: 1, mass: 0.123e-3}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: ptfe, count: 1, mass: 0.123e-3}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: ptfe, count: 1, mass: 0.123e-3}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: ptfe, count: 1, mass: 0.123e-3}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: ptfe, count: 1, mass: 0.123e-3}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: ptfe, count: 1, mass: 0.123e-3}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: ptfe, count: 1, mass: 0.123e-3}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: ptfe, count: 1, mass: 0.123e-3}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: ptfe, count: 1, mass: 0.123e-3}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: ptfe, count: 1, mass: 0.123e-3}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: ptfe, count: 1, mass: 0.123e-3}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: ptfe, count: 1, mass: 0.123e-3}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: ptfe, count: 1, mass: 0.123e-3}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: ptfe, count: 1, mass: 0.123e-3}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: ptfe, count: 1, mass: 0.123e-3}
  - {material: steel316, count: 1, mass: 0.45e-3}
  - {material: ptfe, count: 1, mass: 0.123e-3}
# The paper does not give the drop height of the 0.47 g striker. It was calibrated once so
# that the uniform steel chain's largest wall force rise is the paper's numerical 20 N:
#   python -m analysis calibrate inputs/scenes/uniform_steel_solitary.yaml --target-wall-peak 20
# (prints drop_height: 0.00398991; the rise over every step, not over the output samples).
# Every scene, shock ones included, uses this height.
striker: {material: al2o3, mass: 63.0e-3, drop_height: 0.00399}   # flat-ended rod
wall: {material: steel316}
gravity: 9.81
# Sensors: bead 3 (steel) near the top; bead 16 (PTFE) at mid-chain; bead 29 (steel),
# four beads above the wall.
sensors: {top: 3, middle: 16, bottom: 29}
# Timestep: `simulate --timestep auto --tolerance 1e-6` gives 1.69e-8 s (1 us / 59), the
# accuracy study's error model checked on this scene by runs at half of it (the report's
# accuracy section); 1.25e-8 s is the
# largest round whole fraction of the output interval below it.
run: {duration: 1.0e-2, timestep: 1.25e-8, output_interval: 1.0e-6}   # until the heavy striker has left (5-9 ms)
