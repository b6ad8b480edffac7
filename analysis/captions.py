"""What each figure shows and what to look at: templates/captions/<figure name>.rst, plain
prose that report.md prints under the figure and the HTML report shows as its caption."""

from analysis import paths


def caption(figure: str) -> str:
    """The caption of a figure by its name (file stem), on one line; '' if it has none."""
    path = paths.caption(figure)
    return " ".join(path.read_text().split()) if path.is_file() else ""
