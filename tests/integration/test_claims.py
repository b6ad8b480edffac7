"""The claims measured end to end on a paper scene in both engines (the verdict rules and
the measures on stub runs are in tests/unit/test_claims.py)."""

import numpy as np
import pytest

from analysis import api
from analysis.measure import metrics
from analysis.measure.runs import MemoryRuns
from analysis.paper import claims
from analysis.paths import SCENES


@pytest.mark.lammps
def test_single_container_claims_end_to_end_in_both_engines(tmp_path):
    """The paper's single container, run in both engines in memory (2 ms), measured by the
    claims: the leak's contacts come from the model's sections, and equal the PTFE section's
    interfaces counted by hand (beads 12-21: contacts 11 and 21)."""
    runs = MemoryRuns()
    for engine in ("reference", "lammps"):
        run = api.simulate(SCENES / "single_container_solitary.yaml", engine=engine,
                           workdir=tmp_path / engine)
        runs.add(run.model, run.trajectory)
    rows = {r["key"]: r for r in claims.evaluate(runs, {"single_container_solitary"})}
    assert {"single_wall", "first_rebound_leak", "steel_speed"} <= rows.keys()
    # Same model, same dt: the two engines agree to round-off (1e-9 covers 2e5 steps).
    for row in rows.values():
        np.testing.assert_allclose(row["values"]["lammps"], row["values"]["reference"], rtol=1e-9)
    assert rows["single_wall"]["verdict"].startswith("agrees")
    soft = next(s for s in run.model.sections if s.material == "ptfe")
    assert (soft.contact_above, soft.contact_below) == (11, 21)
    forces = run.trajectory.contact_force_N
    by_hand = metrics.first_rebound_leak(run.time, run.column("energy_ptfe_1_J"),
                                         run.column("energy_steel316_2_J"), forces[:, 11],
                                         forces[:, 21])
    assert rows["first_rebound_leak"]["values"]["lammps"][0] == pytest.approx(by_hand, rel=1e-9)
