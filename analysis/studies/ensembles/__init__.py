"""The chaotic scenes as ensembles of perturbed realisations (inputs/studies/ensembles.yaml)."""
