"""Tier 1: a column at rest stays at rest, free fall is exact, and effects are opt-in."""

import numpy as np
import pytest

from analysis.engines import reference
from analysis.model.effects import AddedForce, Gravity, Wall

COLUMN = [{"material": "steel316", "count": 4}, {"material": "ptfe", "count": 3},
          {"material": "steel316", "count": 3}]
AT_REST = {"material": "al2o3", "mass": 0.47e-3, "velocity": 0.0}
ONE_MS = {"duration": 1.0e-3, "timestep": 1.0e-8, "output_interval": 1.0e-5}


@pytest.mark.parametrize("added", [None, {"beads": [1], "force": 2.38}])
def test_column_on_wall_stays_at_rest(make_model, added):
    model = make_model(chain=COLUMN, striker=AT_REST, wall={"material": "steel316"},
                       gravity=9.81, added_force=added, run=ONE_MS)
    traj = reference.simulate(model)
    # 1e-9 m/s over 1 ms: the bound. Round-off in the equilibrium overlaps
    # (~1e-17 m on 0.05 m positions) drives speeds of order 1e-13 m/s.
    assert np.abs(traj.velocity_m_s).max() < 1e-9
    expected_wall = 9.81 * model.mass.sum() + (2.38 if added else 0.0)
    # The static wall load is the weight of everything plus the magnet, to round-off.
    np.testing.assert_allclose(traj.wall_force_N, expected_wall, rtol=1e-9)


def test_free_fall_is_exact(make_model):
    """Without a wall the whole column falls together; velocity Verlet is exact for a
    constant acceleration, so z(t) = z0 - g t^2 / 2 to round-off."""
    model = make_model(chain=COLUMN, striker=AT_REST, gravity=9.81, run=ONE_MS)
    traj = reference.simulate(model)
    t = traj.time_s[:, None]
    # 1e-12 m: round-off of 1e5 position updates on 0.05 m coordinates (1e5 * 1e-17 m).
    np.testing.assert_allclose(traj.position_m, model.position - 0.5 * 9.81 * t**2,
                               atol=1e-12, rtol=0)
    assert np.abs(traj.contact_force_N).max() < 1e-9  # N; contacts stay (numerically) unloaded


def test_effects_are_opt_in(make_model):
    bare = make_model(chain=COLUMN)
    assert bare.effects == ()
    assert bare.body_force() is None and bare.wall is None
    full = make_model(chain=COLUMN, wall={"material": "steel316"}, gravity=9.81,
                      added_force={"beads": [2, 5], "force": 1.5})
    assert [type(e) for e in full.effects] == [Gravity, AddedForce, Wall]


def _net_force(model, position):
    """Force on every body at the given positions, from the integrator's own force routine."""
    n = model.n_bodies
    g = np.empty(n + 1)
    wall, body = model.wall, model.body_force()
    reference._forces(position, model.radius[:-1] + model.radius[1:], model.contact_stiffness,
                      wall.stiffness if wall else None, model.radius[-1], g)
    return np.array([reference.net_force(g, body, i) for i in range(n)])


@pytest.mark.parametrize("dropped", ["gravity", "added_force", "wall"])
def test_switching_an_effect_off_removes_exactly_its_term(make_model, dropped):
    keys = {"wall": {"material": "steel316"}, "gravity": 9.81,
            "added_force": {"beads": [2, 5], "force": 1.5}}
    full = make_model(chain=COLUMN, **keys)
    without = make_model(chain=COLUMN, **{**keys, dropped: None})
    # Same positions for both (the full model's rest state, squeezed so the wall is loaded).
    position = full.position - 1e-7
    difference = _net_force(full, position) - _net_force(without, position)
    expected = np.zeros(full.n_bodies)
    if dropped == "gravity":
        expected = -9.81 * full.mass
    elif dropped == "added_force":
        expected[[2, 5]] = -1.5
    else:
        expected[-1] = full.wall.stiffness * (full.radius[-1] - position[-1]) ** 1.5
    # Exact up to the rounding of one addition of the term to the other forces (~1e-16 N).
    np.testing.assert_allclose(difference, expected, rtol=1e-12, atol=1e-12)
