"""The studies that run the engines themselves, one sub-package per inputs/studies/<x>.yaml:
accuracy (every method against a converged answer), ensembles (the chaotic scenes as
perturbed realisations), disagreements (each disagreement with the paper examined by runs),
design (the search for the best protector) and dissipation (the damped variants' claims)."""
