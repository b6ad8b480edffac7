"""The report's section on the claims that disagree with the paper: one subsection per study of
the registry (analysis.studies.disagreements), from its result (results/disagreements/<study>.json):
the numbers as tables, the figure with its caption, and the study's own conclusion."""

import json
from pathlib import Path

from analysis import paths
from analysis.captions import caption
from analysis.studies.disagreements import STUDIES, module


def context(root, out: Path) -> dict | None:
    """The section's template context: per study that has run, its result, its numbers as
    the tables show them, its figure and caption; None when no study has run."""
    found = {}
    for name in STUDIES:
        path = paths.disagreement(root, name)
        if not path.is_file():
            continue
        result = json.loads(path.read_text())
        found[name] = {"result": result, "shown": module(name).table(result),
                       "figure": str(paths.disagreement(root, name, "png")
                                     .relative_to(Path(out).parent)),
                       "caption": caption(name)}
    if not found:
        return None
    return {"studies": found, "runs": sum(s["result"]["runs"] for s in found.values()),
            "wall_clock_s": sum(s["result"]["wall_clock_s"] for s in found.values())}
