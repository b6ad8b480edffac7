name: double_container_precompressed_shock
description: >-
  Double granular container 8-5-6-5-8 with the 2.38 N magnetic precompression on the top bead (Fig. 2c).
  Struck by the 63 g Al2O3 rod (shock loading).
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
striker: {material: al2o3, mass: 63.0e-3, drop_height: 0.00399}   # flat-ended rod
wall: {material: steel316}
gravity: 9.81
# The paper's magnetically induced, non-contact compressive force on the top bead.
added_force: {beads: [1], force: 2.38}
# Sensors: bead 4 in the top steel, where the solitary wave has formed (it spans ~5 beads);
# bead 11 in the middle of the first PTFE section (beads 9-13); bead 22 in the middle of
# the second (beads 20-24); bead 29, four beads above the wall, in the bottom steel.
sensors: {top: 4, soft_1: 11, soft_2: 22, bottom: 29}
# Timestep: this scene is chaotic after its predictability horizon (the report gives it), and
# its wall peak cannot be verified to 1e-6 by any timestep (`--timestep auto` reports it so);
# the accuracy study's double_container_shock, a scene like it, has its wall peak before the
# horizon good to 8e-3 at 1e-8 s (the chain amplifies every error). Claims on it are
# statements about a chaotic run and are flagged as such.
run: {duration: 1.0e-2, timestep: 1.0e-8, output_interval: 1.0e-6}   # until the heavy striker has left (5-9 ms)
