"""How much each claim's numbers owe to the timestep: every claim evaluated on reference runs
of its scenes at their own timesteps and at half of them.

Both engines integrate with velocity Verlet at the scenes' timesteps, so their agreement
says nothing of the error they share; halving the timestep does. The change is an estimate
of the claim's own timestep error (for a second-order method, the error at dt is about 4/3
of the change from dt to dt/2). The paper's scenes run at the timestep the accuracy study
recommends for a wall peak within 1e-6 (inputs/scenes/*.yaml), so claims on the wall peak
change by about that; claims on the signals' shape (arrival times, pulse counts, trapped
fractions) carry the signals' larger timestep error, and a count can move by one when a
pulse sits at its threshold. The report shows each claim's change beside it.
"""

from analysis.engines import reference
from analysis.measure.runs import MemoryRuns
from analysis.model import chain
from analysis.paper import claims

TOLERANCE = 1e-6  # a claim value that moves by more than this is flagged in the report


def runs_at(scenes: dict, factor: float) -> MemoryRuns:
    """Reference runs of the scenes (name -> Scene) at factor times their timesteps; each run
    stands for both engines (they agree to round-off at the same timestep)."""
    runs = MemoryRuns()
    for scene in scenes.values():
        model = chain.build(scene.with_run(timestep=scene.run.timestep * factor))
        traj = reference.simulate(model)
        runs.add(model, traj, "reference")
        runs.add(model, traj, "lammps")
    return runs


def sensitivity(scenes: dict) -> list[dict]:
    """Per claim whose scenes are all given: its reference values at the scenes' timesteps
    and at half of them, the largest relative change, and whether the verdict changes."""
    own, half = runs_at(scenes, 1.0), runs_at(scenes, 0.5)
    rows = []
    for a, b in zip(claims.evaluate(own, set(scenes)), claims.evaluate(half, set(scenes)),
                    strict=True):
        x, y = a["values"]["reference"], b["values"]["reference"]
        change = max((abs(p - q) / abs(q) if q else abs(p)) for p, q in zip(x, y, strict=True))
        rows.append({"key": a["key"], "values": x, "values_at_half_timestep": y,
                     "relative_change": change, "verdict_changes": a["verdict"] != b["verdict"],
                     "within_tolerance": change <= TOLERANCE})
    return rows
