# The design search (`snakemake design`, issue 12, item 2; not part of the default run): the
# arrangements of a fixed inventory of beads searched for the best protector under the base
# scene's striker, drop height, gravity, wall and timestep (analysis/paper/design.py).
# Validated against inputs/schemas/design.schema.json. Solitary loading only, so far.

# The beads to arrange: exactly two materials of inputs/materials.yaml, any counts. A bead's
# mass is its material's bead mass in the base scene (else density x volume) unless given.
inventory:
  - {material: steel316, count: 22}
  - {material: ptfe, count: 10}
# The scene whose striker, drop height, gravity, added force, wall, bead diameter and run
# (timestep, output interval) every candidate keeps (a file stem of inputs/scenes/).
base_scene: double_container_solitary
# The judging window: 10 ms, not the base scene's 2 ms. With gravity the 0.47 g striker falls
# back onto the chain after about 16 ms and strikes again, so 10 ms holds the first impact
# only; a 2 ms window would reward arrangements that merely delay the pulse past its end.
# The written scenes run this long.
window: {stop_time: 1.0e-2}
# What is judged: wall_peak (minimised), impulse (minimised), arrival (the dynamic wall force
# first reaching 0.1 N; maximised: later is better) or soft_energy (energy held by the soft
# beads at the window's end; maximised).
objective: wall_peak
# The bottom bead is the inventory's stiffer material (steel on the wall, as in the paper).
steel_on_the_wall: true
# (a) Every arrangement of at most this many blocks (runs of one material), all evaluated.
exhaustive: {max_blocks: 5}
# (b) Simulated annealing over the full space of bead orders: independent starts (random
# arrangements; seeds seed, seed+1, ...), each proposing one move per iteration, the
# temperature falling geometrically over the iterations (on the logarithm of the objective).
annealing:
  starts: 8
  iterations: 1000
  seed: 1
  temperature: {initial: 0.2, final: 0.002}
# How many of the best arrangements are written as scene files under results/design/.
best: 6
