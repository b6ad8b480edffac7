"""The accuracy study (inputs/studies/accuracy.yaml): its runs per scene, figures and report."""

# The study's figures (file stem -> title), named here for the Snakefile (without matplotlib).
FIGURES = {"error_vs_cost": "Error against wall-clock time", "orders": "Observed orders",
           "output_interval": "Wall peak against output interval",
           "cost_vs_n": "Cost against chain length"}
