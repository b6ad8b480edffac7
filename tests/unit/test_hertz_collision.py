"""Two-sphere Hertz collisions in the reference integrator against closed forms.

The analytic values (tests.helpers.analytic) are computed from the paper's E and nu,
independently of analysis.model, so a wrongly mixed cross modulus fails the test."""

import numpy as np
import pytest

from analysis.engines import reference
from tests.helpers import analytic, two_sphere_collision


@pytest.mark.parametrize("mat1,mat2", [("steel316", "steel316"), ("ptfe", "ptfe"),
                                       ("steel316", "ptfe")])
def test_two_bead_collision(make_model, mat1, mat2):
    delta_a, force_a, t_c_a = analytic(mat1, mat2)
    dt = t_c_a / 20000  # 2e4 steps per contact: time-discretisation error ~1e-8, far below 0.5%
    model = two_sphere_collision(make_model, mat1, mat2, timestep=dt, duration=round(1.5 * t_c_a / dt) * dt,
                                 output_interval=dt)
    traj = reference.simulate(model)
    force = traj.contact_force_N[:, 0]
    z = traj.position_m
    overlap = model.radius[0] + model.radius[1] - (z[:, 0] - z[:, 1])
    in_contact = np.flatnonzero(force > 0)
    contact_time = (in_contact[-1] - in_contact[0] + 1) * dt

    # 0.5 %: the bound; the integration error at 2e4 steps per contact is ~1e-6.
    assert overlap.max() == pytest.approx(delta_a, rel=5e-3)
    assert force.max() == pytest.approx(force_a, rel=5e-3)
    # The sampled contact time is exact to one step (5e-5 relative), well inside 0.5 %; the
    # constant 2.868 is itself rounded to 4 digits (3e-4).
    assert contact_time == pytest.approx(t_c_a, rel=5e-3)

    v_before = traj.velocity_m_s[0, 0] - traj.velocity_m_s[0, 1]
    v_after = traj.velocity_m_s[-1, 0] - traj.velocity_m_s[-1, 1]
    assert force[-1] == 0.0  # the bodies have separated
    # Restitution 1 to 1e-6 (the bound): an elastic contact, integrated by a
    # symplectic scheme, returns all energy once the contact has opened.
    assert -v_after / v_before == pytest.approx(1.0, abs=1e-6)
    momentum = traj.velocity_m_s @ model.mass
    # Momentum: the contact force acts equal and opposite, so only round-off remains
    # (1e-12 of the initial momentum covers ~1e5 steps of double-precision sums).
    np.testing.assert_allclose(momentum, momentum[0], rtol=1e-12)
