"""The report: report.md and the HTML report (its short first page report.rst and one page
per section) put together from the paper's side and the studies (analysis.report.document).

Light: the Snakefile reads the sections' names and categories from here.
"""

# The report's sections, in order: name -> the HTML report's category for the section's page
# (None: report.md only). Each is rendered from templates/report_<name>.md.j2; a section whose
# study has not run is left out of report.md.
SECTIONS = {
    "claims": "Claims",
    "dissipation": "Dissipation",
    "cross_code": "Cross-code check",
    "accuracy": "Accuracy",
    "ensembles": "Ensembles",
    "disagreements": "Disagreements",
    "design": "Design",
    "figures": None,  # the HTML report shows each figure as an item of its own
    "provenance": "Provenance",
}
# The claims of the first page's headline (keys of analysis.paper.claims.CLAIMS), in order.
# Four rows: the first page must fit a laptop's window (1366x768) with its title.
HEADLINE = ("uniform_wall", "uniform_over_single", "single_over_double", "uniform_over_double")
