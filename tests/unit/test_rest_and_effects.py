"""A column at rest stays at rest, free fall is exact, and effects are opt-in."""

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


def _net_force(model, position, velocity=None):
    """Force on every body at the given positions (and velocities: zero by default), from the
    integrator's own force routine."""
    n = model.n_bodies
    g = np.empty(n + 1)
    _, radius, k, k_wall, body, gamma, gamma_wall, _ = reference.kernel_arguments(model)
    velocity = np.zeros(n) if velocity is None else velocity
    reference._forces(position, velocity, radius[:-1] + radius[1:], k, k_wall, radius[-1],
                      gamma, gamma_wall, g)
    return np.array([reference.net_force(g, body, i) for i in range(n)])


DAMPING = {"law": "viscoelastic", "coefficient": 1e8}


@pytest.mark.parametrize("dropped", ["gravity", "added_force", "wall", "dissipation"])
def test_switching_an_effect_off_removes_exactly_its_term(make_model, dropped):
    keys = {"wall": {"material": "steel316"}, "gravity": 9.81,
            "added_force": {"beads": [2, 5], "force": 1.5}}
    if dropped == "dissipation":
        # At rest (zero velocities) damping adds nothing: the same forces, with and without.
        keys["dissipation"] = DAMPING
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
    elif dropped == "wall":
        expected[-1] = full.wall.stiffness * (full.radius[-1] - position[-1]) ** 1.5
    # Exact up to the rounding of one addition of the term to the other forces (~1e-16 N).
    np.testing.assert_allclose(difference, expected, rtol=1e-12, atol=1e-12)


def test_damping_term_is_the_lammps_viscoelastic_law(make_model):
    """The damped contact force, written out here from LAMMPS' viscoelastic damping with
    limit_damping (gran_sub_mod_damping.cpp, granular_model.cpp): F = max(k d^1.5 + eta m*
    sqrt(R* d) d(delta)/dt, 0), at the wall m* = bead mass, R* = bead radius."""
    model = make_model(chain=COLUMN, wall={"material": "steel316"}, dissipation=DAMPING)
    assert [e.kind for e in model.effects] == ["wall", "damping"]
    position = model.position - 1e-8 * np.arange(model.n_bodies, 0, -1)  # every contact compressed
    rng = np.random.default_rng(1)
    velocity = rng.normal(0.0, 0.05, model.n_bodies)
    force = _net_force(model, position, velocity)
    r, m, k = model.radius, model.mass, model.contact_stiffness
    delta = r[:-1] + r[1:] - (position[:-1] - position[1:])
    rate = velocity[1:] - velocity[:-1]
    r_star = r[:-1] * r[1:] / (r[:-1] + r[1:])
    r_star[0] = r[1]  # the striker's flat end: R* is the bead's radius
    m_star = m[:-1] * m[1:] / (m[:-1] + m[1:])
    contact = np.maximum(k * delta**1.5 + 1e8 * m_star * np.sqrt(r_star * delta) * rate, 0.0)
    wall_delta = r[-1] - position[-1]
    wall = max(model.wall.stiffness * wall_delta**1.5
               - 1e8 * m[-1] * np.sqrt(r[-1] * wall_delta) * velocity[-1], 0.0)
    expected = np.r_[contact, wall] - np.r_[0.0, contact]
    # The same formula in another order of operations: a few roundings of ~1e-16 each.
    np.testing.assert_allclose(force, expected, rtol=1e-12, atol=1e-9)


def test_every_mix_of_effects_runs_on_one_of_two_compiled_kernels(make_model):
    """An absent wall (stiffness 0) or absent body forces (0) change no force, so every mix of
    wall, gravity and magnet takes the undamped kernel and every damped one the damped kernel:
    a fresh clone compiles two versions (~5 s each), not one per mix. With its wall absent,
    the wall force is exactly +0 at every sample, damped or not."""
    short = {"duration": 1.0e-5, "timestep": 1.0e-8, "output_interval": 1.0e-6}
    mixes = [{}, {"wall": {"material": "steel316"}}, {"gravity": 9.81},
             {"wall": {"material": "steel316"}, "gravity": 9.81,
              "added_force": {"beads": [1], "force": 2.38}}]
    for damped in (False, True):
        for mix in mixes:
            extra = {"dissipation": DAMPING} if damped else {}
            traj = reference.simulate(make_model(chain=COLUMN, run=short, **mix, **extra))
            if "wall" not in mix:  # +0 exactly, as the kernel without a wall had it
                assert (traj.wall_force_N == 0.0).all() and not np.signbit(traj.wall_force_N).any()
    assert len(reference._integrate.signatures) <= 2  # this process: undamped, damped
