"""Metrics and observables on signals with known answers."""

import numpy as np
import pytest

from analysis.engines import reference
from analysis.measure import metrics, observables

T = np.linspace(0.0, 1e-3, 10001)  # s, 0.1 us sampling


def triangle(center, half_width, height, static=0.0):
    return static + height * np.clip(1.0 - np.abs(T - center) / half_width, 0.0, None)


def test_pulse_width_and_arrival_of_a_triangle():
    force = triangle(300e-6, 20e-6, 5.0, static=1.0)
    # Above 10 % of the peak a triangle of half-width w lasts 2 * 0.9 * w; linear
    # interpolation between samples is exact on straight flanks (to rounding).
    assert metrics.pulse_width(T, force) == pytest.approx(36e-6, rel=1e-9)
    assert metrics.arrival_time(T, force) == pytest.approx(282e-6, rel=1e-9)


def test_rise_time_of_a_ramp():
    force = 2.0 + np.clip((T - 100e-6) / 400e-6, 0.0, 1.0) * 10.0
    assert metrics.rise_time(T, force) == pytest.approx(0.8 * 400e-6, rel=1e-9)


def test_impulse_train_and_count():
    force = triangle(200e-6, 10e-6, 4.0) + triangle(500e-6, 10e-6, 2.0) + triangle(800e-6, 10e-6, 1.0)
    # Each triangle's area is h * w; the trapezoidal rule is exact on piecewise-linear data.
    assert metrics.impulse(T, force) == pytest.approx((4.0 + 2.0 + 1.0) * 10e-6, rel=1e-9)
    assert metrics.pulse_count(T, force) == 3  # all above 20 % prominence of the largest
    # Above 0.4 N (10 % of 4 N): from 200 - 9 us (first pulse) to 800 + 6 us (last, 1 N high);
    # 2e-7 s: the train's ends are taken at samples (0.1 us apart), not interpolated.
    assert metrics.train_duration(T, force) == pytest.approx(806e-6 - 191e-6, abs=2e-7)


def test_speed_from_peak_times():
    a, b = triangle(200e-6, 20e-6, 3.0), triangle(260e-6, 20e-6, 3.0)
    assert metrics.speed(T, a, b, 0.03) == pytest.approx(0.03 / 60e-6, rel=1e-9)


def test_sensor_force_is_mean_of_its_two_contacts(make_model):
    model = make_model(chain=[{"material": "steel316", "count": 4}], wall={"material": "steel316"},
                       gravity=9.81, sensors={"top": 2, "bottom": 4})
    traj = reference.simulate(model)
    fc = traj.contact_force_N
    np.testing.assert_array_equal(observables.sensor_force(model, traj, 2), 0.5 * (fc[:, 1] + fc[:, 2]))
    np.testing.assert_array_equal(observables.sensor_force(model, traj, 4),
                                  0.5 * (fc[:, 3] + traj.wall_force_N))


def test_section_energies_vanish_at_rest_and_account_for_the_wave(make_model):
    chain = [{"material": "steel316", "count": 3}, {"material": "ptfe", "count": 3},
             {"material": "steel316", "count": 3}]
    keys = {"chain": chain, "wall": {"material": "steel316"}, "gravity": 9.81,
            "added_force": {"beads": [1], "force": 2.38}}
    rest = make_model(**keys, striker={"material": "al2o3", "mass": 0.47e-3, "velocity": 0.0})
    energies = observables.energies(rest, reference.simulate(rest))
    sections = [k for k in energies if k.startswith(("energy_steel", "energy_ptfe"))]
    assert len(sections) == 3
    # At rest the excess over the static state is zero up to round-off of ~1e-5 J static
    # elastic energies (1e-16 relative): 1e-18 J.
    for key in sections:
        assert np.abs(energies[key]).max() < 1e-18
    struck = make_model(**keys, run={"duration": 3e-4, "timestep": 1e-8, "output_interval": 1e-6})
    traj = reference.simulate(struck)
    energies = observables.energies(struck, traj)
    held = sum(energies[k] for k in sections)
    # The excess energy is convex in the displacements: never negative (to round-off).
    assert held.min() > -1e-15
    # Once the striker has bounced off, the beads hold the energy it gave them: the
    # striker's loss of kinetic energy (plus its potential change) equals what the chain
    # holds, to the energy-conservation error at dt = 1e-8 s (~3e-7 of the striker energy).
    open_ = traj.contact_force_N[:, 0] == 0.0
    last = np.flatnonzero(open_)[-1]
    striker_now = 0.5 * struck.mass[0] * traj.velocity_m_s[last, 0] ** 2 \
        + struck.mass[0] * 9.81 * (traj.position_m[last, 0] - struck.position[0])
    given = struck.striker_energy() - striker_now
    assert held[last] == pytest.approx(given, rel=1e-6)


def test_energy_held_by_any_beads_is_counted_as_a_sections(make_model):
    """observables.held_energy of a section's beads is that section's energy column to the
    last bit (one formula), and of all the beads the sum of the sections' columns."""
    chain = [{"material": "steel316", "count": 3}, {"material": "ptfe", "count": 3},
             {"material": "steel316", "count": 3}]
    model = make_model(chain=chain, wall={"material": "steel316"}, gravity=9.81,
                       run={"duration": 3e-4, "timestep": 1e-8, "output_interval": 1e-6})
    traj = reference.simulate(model)
    energies = observables.energies(model, traj)
    for span in model.sections:
        np.testing.assert_array_equal(
            observables.held_energy(model, traj, span.first_bead, span.last_bead),
            energies[f"energy_{span.label}_J"])
    whole = observables.held_energy(model, traj, 1, model.n_beads)
    total = sum(energies[f"energy_{s.label}_J"] for s in model.sections)
    # The same terms summed in another order: round-off of ~1e-16 of the striker's energy.
    np.testing.assert_allclose(whole, total, rtol=0, atol=1e-12 * model.striker_energy())


def test_the_norm_is_exact_and_the_same_wherever_the_array_lies():
    """metrics.norm: 3-4-12 gives 13 exactly, and the same values at another place in memory
    (a view one double further into a buffer) give the same bits, which numpy's vectorised
    sum does not promise."""
    norm = metrics.norm
    assert norm(np.array([[3.0, 4.0], [12.0, 0.0]])) == 13.0
    values = np.random.default_rng(7).normal(size=4097) * 1e3
    buffer = np.empty(values.size + 1)
    shifted = buffer[1:]
    shifted[:] = values
    assert norm(shifted) == norm(values.copy())
    assert norm(values) == pytest.approx(np.linalg.norm(values), rel=1e-15)  # both near exact
