"""Each disagreement with the paper examined by runs (inputs/studies/disagreements.yaml)."""
