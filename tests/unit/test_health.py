"""analysis.measure.health.check judges a run's energy series given by its caller (the run's
signals table, not evaluated twice) as it judges the series it evaluates itself."""

import numpy as np
import pytest

from analysis import paths, runner
from analysis.engines import reference
from analysis.errors import RunError
from analysis.measure import health, observables
from analysis.model import chain


def test_the_callers_energies_are_judged_as_its_own():
    model = chain.build(runner.load_scene(paths.scene_file("double_container_solitary"),
                                          duration=2e-4))
    traj = reference.simulate(model)
    table = observables.signals(model, traj)
    health.check(model, traj)  # a sound run passes, either way
    health.check(model, traj, energies=table)
    health.check(model, traj, start=100, energies=table)
    # the same series, not recomputed: a total raised by a tenth of the striker's energy
    # from sample 300 on (well past ENERGY_BOUND) is found there, from row 0 or a later start
    doctored = table.copy()
    doctored.loc[300:, "energy_total_J"] += 0.1 * model.striker_energy()
    assert 0.1 > health.ENERGY_BOUND
    for start in (0, 200):
        with pytest.raises(RunError, match=rf"t = {traj.time_s[300]:.6g} s \(reference\): the "
                                           "total energy has drifted"):
            health.check(model, traj, start=start, energies=doctored)
    assert np.array_equal(observables.energies(model, traj)["energy_total_J"],
                          table["energy_total_J"])
