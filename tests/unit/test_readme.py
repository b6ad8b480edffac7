"""The README says what is: its headline table's every number and verdict is recomputed here
from the paper's scenes (reference engine), and it stays under 150 lines with no history."""

import re

from analysis import paths
from analysis.engines import reference
from analysis.measure.runs import MemoryRuns
from analysis.model import chain
from analysis.paper import claims
from analysis.setup import scenes

README = (paths.REPO / "README.md").read_text()


def headline() -> list[list[str]]:
    """The rows of the README's headline table (claim, paper, computed, verdict)."""
    block = README.split("<!-- headline:", 1)[1].split("<!-- end of headline -->", 1)[0]
    rows = [[c.strip() for c in line.strip().strip("|").split("|")]
            for line in block.splitlines() if line.startswith("| ")]
    return rows[1:]  # without the header


def test_every_headline_number_and_verdict_is_what_the_code_computes():
    by_statement = {c.statement: c for c in claims.CLAIMS}
    rows = headline()
    assert len(rows) >= 5
    runs = MemoryRuns()
    for claim_text, paper, computed, verdict in rows:
        claim = by_statement[claim_text]
        for name in claim.scenes:
            if name not in runs.models:
                model = chain.build(scenes.load(paths.scene_file(name)))
                runs.add(model, reference.simulate(model))
        values = claims.measure(claim, runs, "reference")
        assert claim.show(values) == computed, claim.key
        assert paper in (claim.paper_numerical or "-", claim.paper_experimental or "-"), claim.key
        said = claim.verdict(values)
        assert re.match(rf"{re.escape(verdict)}\b", said), (claim.key, said)


def test_the_readme_is_short_and_has_no_history():
    assert len(README.splitlines()) <= 150
    # history: a number it was, a number it became, words of change
    for pattern in (r"\bwas \d", r"\bthen \d", r"\bformer\b", r"\bno longer\b", r"\bused to\b",
                    r"\bnow \d", r"\bbefore the change\b"):
        assert not re.search(pattern, README), pattern


def test_the_check_reads_the_table():
    assert headline()[0][0] == "Wall force of the uniform steel chain, solitary loading"
