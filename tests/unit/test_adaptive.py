"""The adaptive integrator (analysis.engines.adaptive): DOP853 with every contact onset and
separation located as an event, against closed forms, conservation laws, and velocity Verlet
converging to it at second order."""

import numpy as np
import pytest

from analysis.engines import adaptive, reference
from analysis.measure import observables
from analysis.model import hertz
from tests.helpers import BEAD_D, MASS, SPEED

# A short chain with every effect: steel on PTFE on steel, on a steel wall, under gravity.
# The 0.47 g striker's pulse reaches the wall within 0.2 ms and opens and closes contacts.
SHORT = {"chain": [{"material": "steel316", "count": 3}, {"material": "ptfe", "count": 2},
                   {"material": "steel316", "count": 2}],
         "wall": {"material": "steel316"}, "gravity": 9.81}
DURATION = 2.0e-4
OUTPUT = 1.0e-6


def _short(make_model, timestep=1.0e-8, output_interval=OUTPUT, **changes):
    run = {"duration": DURATION, "timestep": timestep, "output_interval": output_interval}
    return make_model(**{**SHORT, **changes}, run=run)


@pytest.mark.parametrize("mat1,mat2", [("steel316", "steel316"), ("ptfe", "ptfe"),
                                       ("steel316", "ptfe")])
def test_two_body_collision_matches_closed_forms(make_model, mat1, mat2):
    """The striker (of mat1, with a tip of the bead's radius) hits one free bead of mat2: no
    wall, no gravity. Samples every t_c / 2000, so one falls on the peak at t_c / 2."""
    striker = {"material": mat1, "mass": MASS[mat1], "velocity": SPEED, "tip_radius": BEAD_D / 2}
    chain = [{"material": mat2, "count": 1, "mass": MASS[mat2]}]
    probe = make_model(chain=chain, striker=striker)
    m_star = hertz.reduced_mass(probe.mass[0], probe.mass[1])
    k = float(probe.contact_stiffness[0])
    t_c = float(hertz.contact_time(m_star, k, SPEED))
    dt = t_c / 2000
    model = make_model(chain=chain, striker=striker,
                       run={"duration": 3000 * dt, "timestep": dt, "output_interval": dt})
    traj, stats = adaptive.integrate(model)

    overlap = observables.contact_overlap(model, traj)[:, 0]
    # The peak is at t_c / 2 by symmetry (the bodies start touching), sample 1000 to 1e-16.
    # 1e-9: the integration error at rtol 1e-12 is ~1e-11 (measured 1.2e-11).
    assert overlap[1000] == pytest.approx(hertz.peak_overlap(m_star, k, SPEED), rel=1e-9)
    assert overlap.argmax() == 1000
    # One switch: the separation of contact 0, located on the dense output. 1e-9: the
    # located time is good to ~1e-11 (measured 3e-12); the closed form's integral constant
    # is exact to 2e-13.
    assert stats.events == 1 and stats.event_contact[0] == 0 and not stats.event_closes[0]
    assert stats.event_time_s[0] == pytest.approx(t_c, rel=1e-9)
    assert traj.contact_force_N[-1, 0] == 0.0 and overlap[-1] < 0.0

    momentum = traj.velocity_m_s @ model.mass
    # Runge-Kutta stages and their dense output conserve linear invariants exactly: only the
    # round-off of ~50 steps remains (measured 4e-16).
    np.testing.assert_allclose(momentum, momentum[0], rtol=1e-14)
    energy = observables.energies(model, traj)["energy_total_J"]
    # 1e-10 of the striker's energy: DOP853 at rtol 1e-12 loses ~2e-11 over the collision.
    assert np.abs(energy - energy[0]).max() < 1e-10 * model.striker_energy()
    v_before = traj.velocity_m_s[0, 0] - traj.velocity_m_s[0, 1]
    v_after = traj.velocity_m_s[-1, 0] - traj.velocity_m_s[-1, 1]
    assert -v_after / v_before == pytest.approx(1.0, abs=1e-10)  # elastic: measured 1e-11


def _vertex_peak(time_s, force):
    """The largest value of the parabola through the largest sample and its two neighbours:
    a peak estimate free of the O(dt^2) error of picking a sample."""
    i = int(np.argmax(force))
    a, b, c = force[i - 1:i + 2]
    return b - (c - a) ** 2 / (8.0 * (a - 2.0 * b + c))


def test_verlet_converges_to_the_adaptive_answer_at_second_order(make_model):
    exact = adaptive.simulate(_short(make_model))
    scale = exact.contact_force_N.max()
    rise = exact.wall_force_max_N - exact.wall_force_N[0]
    peak_errors, force_errors = [], []
    for dt in (2e-8, 1e-8):
        # Verlet samples every step: the peak estimate below and, every OUTPUT / dt samples,
        # the adaptive run's sample times.
        traj = reference.simulate(_short(make_model, timestep=dt, output_interval=dt))
        every = round(OUTPUT / dt)
        np.testing.assert_allclose(traj.time_s[::every], exact.time_s, rtol=1e-15, atol=0)
        force_errors.append(np.abs(traj.contact_force_N[::every] - exact.contact_force_N).max()
                            / scale)
        peak_errors.append(abs(_vertex_peak(traj.time_s, traj.wall_force_N)
                               - exact.wall_force_max_N) / rise)
    # Second order: halving dt divides Verlet's error by 4. +-0.2: the dt^4 term and the
    # contact onsets move the ratio by < 1 % here (measured 4.006 on the forces, 4.002 on the
    # peak); the adaptive answer's own error (~1e-11) is 1e-4 of Verlet's at dt = 1e-8.
    assert force_errors[0] / force_errors[1] == pytest.approx(4.0, abs=0.2)
    assert peak_errors[0] / peak_errors[1] == pytest.approx(4.0, abs=0.2)
    assert force_errors[1] < 1e-5 and peak_errors[1] < 1e-6  # measured 5.9e-7, 5.6e-8


def test_energy_is_conserved(make_model):
    model = _short(make_model)
    traj, stats = adaptive.integrate(model)
    assert stats.events > 0  # contacts opened and closed: the events were exercised
    energy = observables.energies(model, traj)["energy_total_J"]
    # 1e-10 of the striker's energy (measured 3e-11 at rtol 1e-12): DOP853 is not symplectic,
    # its energy error is the accumulated local error, ~10 rtol over this run.
    assert np.abs(energy - energy[0]).max() < 1e-10 * model.striker_energy()


def test_trajectory_is_the_reference_integrators_shape(make_model):
    model = _short(make_model)
    traj, stats = adaptive.integrate(model)
    verlet = reference.simulate(model)
    assert (traj.engine, traj.integrator) == ("reference", "adaptive")
    assert np.array_equal(traj.time_s, verlet.time_s)  # the same sample times, exactly
    assert traj.position_m.shape == verlet.position_m.shape
    assert traj.contact_force_N.shape == verlet.contact_force_N.shape
    assert traj.steps == stats.steps > 0
    assert traj.timestep_s == pytest.approx(DURATION / traj.steps, rel=1e-12)  # the mean step
    assert traj.wall_clock_s > 0.0
    # The initial state is the model's, and forces follow from positions by the Hertz law.
    assert np.array_equal(traj.position_m[0], model.position)
    overlap = observables.contact_overlap(model, traj)
    expected = model.contact_stiffness * np.maximum(overlap, 0.0) ** 1.5
    # 1e-9 N: overlaps from the returned absolute positions lose ~1e-17 m to round-off,
    # i.e. 1.5 k delta^0.5 1e-17 m ~ 1e-10 N (measured 7.6e-11 N).
    np.testing.assert_allclose(traj.contact_force_N, expected, rtol=0, atol=1e-9)

    bare = adaptive.simulate(_short(make_model, wall=None, gravity=None))
    assert bare.wall_force_max_N == 0.0 and bare.wall_force_max_time_s == 0.0
    assert not bare.wall_force_N.any()


def test_wall_peak_is_located_on_the_continuous_solution(make_model):
    fine = adaptive.simulate(_short(make_model))
    coarse = adaptive.simulate(_short(make_model, output_interval=2.0e-5))
    # The steps do not depend on the sample times, and the peak is found between them: the
    # same to the last bit, at any output interval, and above every sample.
    assert coarse.wall_force_max_N == fine.wall_force_max_N
    assert coarse.wall_force_max_time_s == fine.wall_force_max_time_s
    assert fine.wall_force_max_N >= fine.wall_force_N.max() > coarse.wall_force_N.max()
    # Velocity Verlet's largest wall force over its steps at dt = 1e-9: its integration
    # error (~4e-10 from the dt^2 law above) plus the error of picking a step (< 1e-10):
    # measured 2.3e-10. Its time is a step's, within dt / 2 of the peak plus Verlet's
    # O(dt^2) shift of it (measured 2.4e-10 s).
    verlet = reference.simulate(_short(make_model, timestep=1e-9))
    assert verlet.wall_force_max_N == pytest.approx(fine.wall_force_max_N, rel=2e-9)
    assert verlet.wall_force_max_time_s == pytest.approx(fine.wall_force_max_time_s, abs=1e-9)


def test_convergence_report(make_model):
    report = adaptive.convergence(_short(make_model), rtol=1e-12, factor=100.0)
    assert report.wall_peak_N > 1.0  # N: the pulse reached the wall
    # At rtol 1e-10 against 1e-12: measured 5e-11 on the wall peak, 3e-9 on the forces.
    assert report.wall_peak_rel_diff < 1e-8
    assert report.contact_force_rel_diff < 1e-7 and report.wall_force_rel_diff < 1e-7


def test_a_touch_between_two_samples_is_caught():
    """_suspects on hand-made samples of two bodies (striker and one bead, no wall): the
    open contact's gap closes and reopens between samples 0 and 1 (rates +1 and -1 m/s, gap
    1e-12 m at both): the tangents meet 5e-10 m past contact, a kind-1 (hidden) row for
    interval 0. With a 1e-6 m gap the tangents stay below contact: no row."""
    ts = np.array([0.0, 1e-9, 2e-9])
    y = np.array([[0.0, 0.0, 1e-9],    # u of the striker (m): down and back, then up
                  [0.0, 0.0, 0.0],     # u of the bead
                  [-1.0, 1.0, 1.0],    # v of the striker (m/s)
                  [0.0, 0.0, 0.0]])    # v of the bead
    open_ = np.zeros(2)
    for gap, expected in ((1e-12, [[0, 0, 1]]), (1e-6, np.zeros((0, 3)))):
        rows = adaptive._suspects(y, ts, open_, np.array([-gap, -1.0]), 1e-6, False, -1)
        np.testing.assert_array_equal(rows, expected)
    # The same contact overlapping (by 1e-12 m) and closing at sample 1: a sign change in
    # interval 0.
    y[0, 1], y[2, 1] = -2e-12, -1.0
    rows = adaptive._suspects(y, ts, open_, np.array([-1e-12, -1.0]), 1e-6, False, -1)
    np.testing.assert_array_equal(rows, [[0, 0, 0]])


def test_the_compiled_dense_output_is_scipys_bit_for_bit():
    """adaptive._Dense evaluates scipy's DOP853 interpolant in compiled code: on a real step
    of an oscillator, at many points and at one, the same bits as scipy's own evaluator (its
    operations are elementwise, in the same order), transposed the same way."""
    from scipy.integrate import DOP853
    solver = DOP853(lambda t, y: np.array([y[1], -y[0] * (1.0 + y[0] ** 2)]), 0.0,
                    np.array([1.0, 0.3]), 10.0, rtol=1e-9, atol=1e-12)
    for _ in range(5):
        solver.step()
    scipy_sol = solver.dense_output()
    ours = adaptive._Dense(scipy_sol)
    ts = np.linspace(scipy_sol.t_old, scipy_sol.t, 101)
    assert ours(ts).tobytes() == scipy_sol(ts).tobytes()
    assert ours(ts).flags.f_contiguous and ours(ts).shape == scipy_sol(ts).shape
    for t in ts[::10]:
        assert ours(float(t)).tobytes() == scipy_sol(t).tobytes()
