"""The design search (inputs/studies/design.yaml): its space, search, verified results, figure and report."""
