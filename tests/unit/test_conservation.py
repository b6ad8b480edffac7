"""Energy conservation of the undamped chain and the solitary-wave speed."""

import math

import numpy as np
import pytest

from analysis.engines import reference
from analysis.measure import observables
from analysis.model import chain, hertz
from analysis.paths import REPO
from analysis.setup import scenes


def _energy_error(scene, timestep):
    model = chain.build(scene.with_run(timestep=timestep))
    traj = reference.simulate(model)
    total = observables.energies(model, traj)["energy_total_J"]
    return np.abs(total - total[0]).max() / model.striker_energy()


def test_energy_error_is_small_and_shrinks_as_dt_squared():
    """The 32-bead double container (gravity, wall, magnet) over the first 0.5 ms."""
    scene = scenes.load(REPO / "inputs/scenes/double_container_precompressed_solitary.yaml")
    scene = scene.with_run(duration=5.0e-4)
    timesteps = [5e-8, 2.5e-8, 1.25e-8]
    errors = [_energy_error(scene, dt) for dt in timesteps]
    # At dt = 1.25e-8 s (near the paper scenes' 1e-8 s) the energy error stays below 1e-6 of
    # the striker's energy: velocity Verlet's bounded O(dt^2) error (measured 4.9e-7).
    assert errors[-1] < 1e-6
    orders = [math.log2(a / b) for a, b in zip(errors[:-1], errors[1:], strict=True)]
    # Second order: halving dt divides the error by 4 (order 2); +-0.2 allows for the
    # non-smooth Hertz onset at contact opening and closing.
    assert orders == pytest.approx([2.0, 2.0], abs=0.2)


def test_solitary_wave_speed_matches_nesterenko(make_model):
    """A 70-bead steel chain (no gravity, no wall): a steady solitary wave forms within a
    few bead diameters; its speed between beads 30 and 60 against Nesterenko's formula."""
    steel = {"density": 8000.0, "E": 193e9, "nu": 0.30}
    model = make_model(chain=[{"material": "steel316", "count": 70}],
                       striker={"material": "steel316", "mass": 8000.0 * math.pi * 4.76e-3**3 / 6,
                                "velocity": 0.3, "tip_radius": 4.76e-3 / 2},
                       run={"duration": 1.2e-3, "timestep": 1.0e-8, "output_interval": 1.0e-7})
    traj = reference.simulate(model)
    first, last = 30, 60
    t = traj.time_s
    arrival = [t[np.argmax(traj.contact_force_N[:, c])] for c in (first, last)]
    # Bead centres are one diameter apart up to the overlaps (~1e-6 m, 2e-4 of D).
    speed = (last - first) * 4.76e-3 / (arrival[1] - arrival[0])
    peak = traj.contact_force_N[:, first:last + 1].max(axis=0).mean()
    expected = hertz.solitary_wave_speed(steel["E"], steel["nu"], steel["density"], 4.76e-3, peak)
    # 3 %: the bound; the formula's 0.68 and the long-wave approximation behind it
    # are accurate to about 1-2 % for the discrete chain.
    assert speed == pytest.approx(expected, rel=0.03)
