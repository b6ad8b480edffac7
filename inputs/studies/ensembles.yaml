# Ensembles for the chaotic scenes (analysis/studies/ensembles/study.py), validated against
# inputs/schemas/ensembles.schema.json. Every scene whose predictability horizon is shorter
# than its run (its comparison.json says chaotic) is run as an ensemble of realisations,
# with the other scenes of the claims that use it; each claim is then decided on the ensemble.
realisations: 64          # reference runs per scene
lammps_realisations: 8    # the first 8 realisations also in LAMMPS (both engines, same draws)
seed: 2006
# Perturbations, each a relative standard deviation of a normal distribution:
# the striker's impact speed: 1 %, the reproducibility of a hand-set drop height of ~4 mm
# (and, for the 63 g striker, of its release): one draw per realisation, shared by its scenes.
striker_speed_spread: 0.01
# each bead's mass, drawn per bead: the beads' tolerance. Grade-100 steel balls of 4.76 mm
# hold their diameter to +-2.5 um (mass, as d^3: +-0.16 %); PTFE balls to about +-25 um
# (+-1.6 %); taken as the standard deviations.
bead_mass_spread:
  steel316: 0.0016
  ptfe: 0.016
# A claim holds on the ensemble if it holds in at least this fraction of the realisations,
# fails if it holds in at most 1 - this fraction, and is undecided in between.
decisive_fraction: 0.8
