name: single_container_shock
description: >-
  Single granular container (Fig. 1): 11 steel, 10 PTFE, 11 steel beads on a steel wall.
  Struck by the 63 g Al2O3 rod (shock loading).
bead_diameter: 4.76e-3
chain:                    # top to bottom
  - {material: steel316, count: 11, mass: 0.45e-3}
  - {material: ptfe, count: 10, mass: 0.123e-3}
  - {material: steel316, count: 11, mass: 0.45e-3}
# The paper does not give the drop height of the 0.47 g striker. It was calibrated once so
# that the uniform steel chain's largest wall force rise is the paper's numerical 20 N:
#   python -m analysis calibrate inputs/scenes/uniform_steel_solitary.yaml --target-wall-peak 20
# (prints drop_height: 0.00398991; the rise over every step, not over the output samples).
# Every scene, shock ones included, uses this height.
striker: {material: al2o3, mass: 63.0e-3, drop_height: 0.00399}   # flat-ended rod
wall: {material: steel316}
gravity: 9.81
# Sensors: bead 4 in the top steel, where the solitary wave has formed (it spans ~5 beads);
# bead 16 in the middle of the PTFE section (beads 12-21), where the pulse is trapped;
# bead 29, four beads above the wall, in the bottom steel.
sensors: {top: 4, soft: 16, bottom: 29}
# The figures across scenes that show this scene (analysis.paper.figures).
figures: [soft_energy]
# Timestep: this scene is chaotic after its predictability horizon (the report gives it), and
# its wall peak cannot be verified to 1e-6 by any timestep (`--timestep auto` reports it so);
# the accuracy study's double_container_shock, a scene like it, has its wall peak before the
# horizon good to 8e-3 at 1e-8 s (the chain amplifies every error). Claims on it are
# statements about a chaotic run and are flagged as such.
run: {duration: 1.0e-2, timestep: 1.0e-8, output_interval: 1.0e-6}   # until the heavy striker has left (5-9 ms)
