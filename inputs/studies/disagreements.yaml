# The disagreement studies (`snakemake disagreements`, part of the default run): each row of
# the claims table that disagrees with the paper (analysis/paper/claims.py: alternating_worse,
# gravity_weak, precompression_peak, steel_speed) examined by reference runs that test
# candidate explanations (analysis/studies/disagreements/<study>.py); the scenes are the claims' own.
# Validated against inputs/schemas/disagreements.schema.json.

# The alternating chain against the double container, under both strikers (the scenes of the
# claims alternating_worse and alternating_no_reflections). Each reading of "one-by-one
# alternating" replaces the chain of the claim's alternating scene: segments from the top
# down, a run of one material or `alternate` (beads of the two materials in turn, the first
# on top); a material's beads weigh what they do in that scene.
alternating:
  readings:
    - name: all_32_steel_top
      label: all 32 beads alternating, steel on top, PTFE on the wall (the claim's scenes)
      chain: [{alternate: [steel316, ptfe], count: 32}]
    - name: all_32_ptfe_top
      label: all 32 beads alternating, PTFE on top, steel on the wall
      chain: [{alternate: [ptfe, steel316], count: 32}]
    - name: soft_section
      label: only the double container's beads 9-24 alternating (8 steel at each end; 8 PTFE)
      chain: [{material: steel316, count: 8}, {alternate: [ptfe, steel316], count: 16},
              {material: steel316, count: 8}]
    - name: same_beads
      label: the double container's 10 PTFE beads one by one between steel (22 steel, 10 PTFE)
      chain: [{material: steel316, count: 6}, {alternate: [ptfe, steel316], count: 19},
              {material: steel316, count: 7}]
  # Realisations of every arrangement: the striker's speed scaled by 1 + u, u drawn uniformly
  # from [-spread, spread] with this seed (1 %: how well a drop height sets the speed); every
  # arrangement sees the same speeds. The double container under shock is chaotic after a
  # few ms, so one run is one sample: the study reports median and range.
  realisations: {count: 16, striker_speed_spread: 0.01, seed: 11}
  # Transmitted energy: the most energy the bottom beads (the double container's bottom steel
  # section) hold at once, as a fraction of the striker's energy.
  bottom_beads: 8

# Gravity: the single container's wall peak with and without gravity (the scenes of the claim
# gravity_weak) at striker energies scaled by log-spaced factors (the paper's, 1, always in).
gravity:
  energy_factors: {smallest: 0.3, largest: 30.0, count: 13}

# Precompression: the double container's wall peak, impulse and pulse count (the claims
# precompression_peak, _impulse, _pulses) against the added force on the top bead, evenly
# spaced in N (the paper's 2.38 N always in).
precompression:
  forces: {smallest: 0.0, largest: 5.0, count: 41}

# The steel wave speed (the claim steel_speed): its time of flight at the pulse peak over
# striker energies scaled by log-spaced factors (1 always in), and between these pairs of
# beads of the top steel section (first, last; the claim's is 4, 10).
steel_speed:
  energy_factors: {smallest: 0.01, largest: 3.0, count: 15}
  sensor_pairs: [[2, 6], [4, 10], [6, 10], [2, 10]]
