# The design search (`snakemake design`, issue 12; not part of the default run): the
# arrangements of a fixed inventory of beads searched for the best protector under each
# loading, the best written as scene files and run through the normal pipeline in both
# engines (analysis.studies.design.space, design_search, design_results).
# Validated against inputs/schemas/design.schema.json.

# The beads to arrange: exactly two materials of inputs/materials.yaml, any counts. A bead's
# mass is its material's bead mass in the first loading's base scene (else density x volume)
# unless given.
inventory:
  - {material: steel316, count: 22}
  - {material: ptfe, count: 10}
# What is judged: wall_peak (minimised), impulse (minimised), arrival (the dynamic wall force
# first reaching 0.1 N; maximised: later is better) or soft_energy (energy held by the soft
# beads at the window's end; maximised).
objective: wall_peak
# The bottom bead is the inventory's stiffer material (steel on the wall, as in the paper).
steel_on_the_wall: true
# How many of the best arrangements per loading are written as scene files and verified.
best: 5
# The written scenes' timestep: the largest the accuracy study's error model gives for this
# relative error of the wall peak, verified on the scene (`simulate --timestep auto`); a
# scene that cannot be verified (chaotic) keeps its base scene's timestep.
timestep_tolerance: 1.0e-6
# The chains every loading also runs, to measure the reductions against (scene file stems).
yardsticks:
  double_container: double_container_solitary
  uniform_steel: uniform_steel_solitary
loadings:
  # The 0.47 g striker. Judging window 10 ms, not the base scene's 2 ms: with gravity the
  # striker falls back onto the chain after about 16 ms and strikes again, so 10 ms holds the
  # first impact only; a 2 ms window would reward arrangements that merely delay the pulse.
  solitary:
    base_scene: double_container_solitary   # striker, drop height, gravity, wall, timestep
    window: {stop_time: 1.0e-2}
    # (a) Every arrangement of at most max_blocks blocks (runs of one material), in jobs of
    # `batch` candidates: 9661 of at most 6 blocks (57 541 of at most 7: about 11 min more of
    # one core at ~85 candidates/s).
    exhaustive: {max_blocks: 6, batch: 2000}
    # (b) Independent starts over all bead orders (one job each; seeds seed, seed+1, ...):
    # parallel tempering of `replicas` replicas at temperatures (on the logarithm of the
    # objective) geometric from initial to final, `sweeps` sweeps of one move per replica and
    # exchanges between neighbouring temperatures; then, with polish, steepest descent from
    # the start's best over every order one move away, until none is better.
    annealing:
      starts: 8
      replicas: 8
      sweeps: 1000
      seed: 1
      # the good local minima differ by 1-7 % (log 0.01-0.07): the ladder spans that scale
      temperature: {initial: 0.06, final: 0.002}
      polish: true
  # The 63 g striker: chaotic after a few ms, so each arrangement is judged on realisations
  # drawn as inputs/studies/ensembles.yaml draws them (striker speed 1 %, bead masses), the
  # same draws for every arrangement, by their median wall peak; the written scenes run the
  # same realisations in the reference and the first lammps_realisations in LAMMPS.
  shock:
    base_scene: double_container_shock      # until the heavy striker has left (5-9 ms)
    window: {stop_time: 1.0e-2}
    ensemble: {realisations: 8, lammps_realisations: 4, statistic: median}
    exhaustive: {max_blocks: 4, batch: 110}
    # A candidate costs 8 realisations of 10^6 steps here: a few tempering sweeps and no
    # polish (a neighbourhood is ~500 candidates, ~3 min each on one core).
    annealing:
      starts: 4
      replicas: 4
      sweeps: 15
      seed: 1
      temperature: {initial: 0.2, final: 0.005}
      polish: false
