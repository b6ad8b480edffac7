"""What the paper scenes' timesteps do to the claims: every claim value (reference engine)
at each scene's own timestep against the same at another timestep (default 1e-8 s, the
former one), printed where they differ by more than 1e-6 relative, with the largest change.

Run: .venv/bin/python benchmarks/timestep_claims.py [--against 1e-8]   (about 20 s)
"""

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from analysis import paths  # noqa: E402
from analysis.engines import reference  # noqa: E402
from analysis.measure.runs import MemoryRuns  # noqa: E402
from analysis.model import chain  # noqa: E402
from analysis.paper import claims  # noqa: E402
from analysis.setup import scenes  # noqa: E402


def claims_at(timestep: float | None) -> list[dict]:
    """The claims rows with every scene at its own timestep (None) or at this one; the
    reference run stands for both engines (they agree to round-off at the same timestep)."""
    runs = MemoryRuns()
    for path in sorted(paths.SCENES.glob("*.yaml")):
        scene = scenes.load(path)
        model = chain.build(scene if timestep is None else scene.with_run(timestep=timestep))
        traj = reference.simulate(model)
        runs.add(model, traj, "reference")
        runs.add(model, traj, "lammps")
    return claims.evaluate(runs, set(runs.models))


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", type=float, default=1e-8, help="timestep (s)")
    args = parser.parse_args(argv)
    own, other = claims_at(None), claims_at(args.against)
    worst = 0.0
    for a, b in zip(own, other, strict=True):
        for x, y in zip(a["values"]["reference"], b["values"]["reference"], strict=True):
            change = abs(x - y) / abs(y) if y else 0.0
            worst = max(worst, change)
            if change > 1e-6:
                print(f"{a['key']:28s} {y:.8g} -> {x:.8g}  ({change:.2e})"
                      f"{'' if a['verdict'] == b['verdict'] else '  VERDICT CHANGES'}")
    print(f"largest relative change of a claim value: {worst:.2e}")


if __name__ == "__main__":
    main()
