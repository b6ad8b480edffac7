"""The report's design section, from the design study's results (design.json)."""

import json
from pathlib import Path

from analysis import paths
from analysis.captions import caption
from analysis.studies.design.results import AGREE_REL, P_REJECT, engines_apart


def report_context(root, out) -> dict | None:
    """The report's design section: design.json with its figure, and each row's cell on how
    far apart the engines are (results.engines_apart); None when the design study has not run
    (`snakemake design`)."""
    record_path = paths.design_file(root, paths.DESIGN_RECORD)
    if not record_path.is_file():
        return None
    record = json.loads(record_path.read_text())
    for entry in record["loadings"].values():
        for row in [*entry["ranking"], *entry["yardsticks"].values()]:
            row["apart"] = engines_apart(row, record["ensembles"].get(row["scene"]))
    return {**record, "figure": str(paths.design_file(root, f"{paths.DESIGN_FIGURE}.png")
                                    .relative_to(Path(out).parent)),
            "caption": caption("design_space_time"), "agree_rel": AGREE_REL,
            "p_reject": P_REJECT}
