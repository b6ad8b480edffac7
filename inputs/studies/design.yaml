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
    # `batch` candidates: 57 541 of at most 7 blocks, about 6.6 min of one core at ~145
    # candidates/s (measured, issue 22). The best of them has 6 blocks, P2-S18-P1-S3-P7-S1,
    # 0.670 N (0.30 x the double container): no arrangement of at most 7 blocks is lower,
    # so the good ones the starts find (8-10 blocks) lie outside it.
    exhaustive: {max_blocks: 7, batch: 2000}
    # (b) Independent starts over all bead orders (one job each; seeds seed, seed+1, ...):
    # parallel tempering of `replicas` replicas at temperatures (on the logarithm of the
    # objective) geometric from initial to final, `sweeps` sweeps of one move per replica and
    # exchanges between neighbouring temperatures; with block_moves, a whole block moved to
    # another place is a fourth kind of move. Then, with polish, steepest descent from the
    # start's best over every order one move away, and with block_moves every order one block
    # move away too (a variable-neighbourhood descent), until none is better.
    annealing:
      starts: 8
      replicas: 12
      # the 7 of 8 starts that end within 1 % of the best first met their end at sweeps
      # 186-1935 (with 1000 sweeps, 3 of 8 ended within 1 %; issue 22)
      sweeps: 3000
      seed: 1
      # the ladder matched to the moves' sizes: from the 300 best arrangements the previous
      # search met (8 replicas at 0.06-0.002), one move raises the log wall peak by 0.38 at
      # the median (0.075 at the 10th percentile), so the hottest replica here takes a typical
      # move (exp(-0.38/0.4) ~ 0.4) and leaves a basin, the coldest refines within 0.2 %;
      # that one, whose hottest took a typical move with probability ~0.002, left 1 of 8
      # starts within 1 % of the best, with block moves too
      temperature: {initial: 0.4, final: 0.002}
      polish: true
      block_moves: true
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
