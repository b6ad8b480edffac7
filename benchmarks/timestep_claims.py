"""What the paper scenes' timesteps do to the claims: every claim value (reference engine)
at each scene's own timestep against the same at half of it (analysis.paper.claims_timestep,
which the pipeline's accuracy rule also writes to results/accuracy/claims_timestep.json),
printed where they differ by more than its TOLERANCE, with the largest change.

Run: .venv/bin/python benchmarks/timestep_claims.py   (about 30 s)
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from analysis import paths  # noqa: E402
from analysis.paper import claims_timestep  # noqa: E402
from analysis.setup import scenes  # noqa: E402


def main() -> None:
    loaded = {p.stem: scenes.load(p) for p in sorted(paths.SCENES.glob("*.yaml"))}
    rows = claims_timestep.sensitivity(loaded)
    for row in rows:
        if not row["within_tolerance"]:
            print(f"{row['key']:28s} {row['values_at_half_timestep']} -> {row['values']} "
                  f"({row['relative_change']:.2e})"
                  f"{'  VERDICT CHANGES' if row['verdict_changes'] else ''}")
    print(f"largest relative change of a claim value: "
          f"{max(r['relative_change'] for r in rows):.2e} over {len(rows)} claims")


if __name__ == "__main__":
    main()
