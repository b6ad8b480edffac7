"""How a peak, a width, a speed, a rise time, a leak and a train are measured on a signal.

Every function takes sampled series (time in s, force in N, energy in J) and works on the
*dynamic* part of a force, its rise above the value at t = 0 (the static load). The
report quotes the docstrings of these functions as the methods under its table.
"""

import math

import numpy as np

PULSE_LEVEL = 0.1  # fraction of a pulse's peak that bounds it (arrival, width, train)


def norm(x: np.ndarray) -> float:
    """The L2 norm of all of x's values, its sum of squares exactly rounded (math.fsum): the
    same bits whatever the array's place in memory (numpy's vectorised sums, and BLAS, round
    differently with its alignment, in the last bits)."""
    return math.sqrt(math.fsum(np.square(np.asarray(x, dtype=float)).ravel().tolist()))


def dynamic(force: np.ndarray) -> np.ndarray:
    """The force minus its static value at t = 0."""
    return force - force[0]


def _crossing(t, x, level, start=0):
    """First time at or after index start when x reaches level, linearly interpolated."""
    above = np.flatnonzero(x[start:] >= level)
    if above.size == 0:
        return np.nan
    i = start + above[0]
    if i == 0:
        return t[0]
    return t[i - 1] + (level - x[i - 1]) / (x[i] - x[i - 1]) * (t[i] - t[i - 1])


def first_pulse(force):
    """Index of the first pulse's peak: the first local maximum of the dynamic force that
    reaches half of its largest value."""
    x = dynamic(force)
    from scipy.signal import find_peaks  # here: scipy costs 0.5 s to import, most steps skip it
    peaks, _ = find_peaks(x, height=0.5 * x.max())
    return int(peaks[0]) if peaks.size else int(np.argmax(x))


def arrival_time(t, force) -> float:
    """Arrival of the first pulse: when its dynamic force first reaches 10 % of that
    pulse's peak."""
    x = dynamic(force)
    return _crossing(t, x, PULSE_LEVEL * x[first_pulse(force)])


def pulse_width(t, force) -> float:
    """Duration of the first pulse: the time its dynamic force stays above 10 % of its peak."""
    x = dynamic(force)
    i = first_pulse(force)
    level = PULSE_LEVEL * x[i]
    below_before = np.flatnonzero(x[:i] < level)
    below_after = np.flatnonzero(x[i:] < level)
    if below_before.size == 0 or below_after.size == 0:
        return np.nan
    j, k = below_before[-1], i + below_after[0]
    t_up = t[j] + (level - x[j]) / (x[j + 1] - x[j]) * (t[j + 1] - t[j])
    t_down = t[k - 1] + (x[k - 1] - level) / (x[k - 1] - x[k]) * (t[k] - t[k - 1])
    return t_down - t_up


def train_duration(t, force) -> float:
    """Length of the train of pulses: from the first to the last time the dynamic force is
    above 10 % of its largest value within the run."""
    x = dynamic(force)
    above = np.flatnonzero(x >= PULSE_LEVEL * x.max())
    return float(t[above[-1]] - t[above[0]])


def rise_time(t, force) -> float:
    """Rise time: from the first time the dynamic force reaches 10 % of its largest value
    to the first time it reaches 90 %."""
    x = dynamic(force)
    return _crossing(t, x, 0.9 * x.max()) - _crossing(t, x, 0.1 * x.max())


def pulse_count(t, force, prominence=0.2) -> int:
    """Number of separate pulses: local maxima of the dynamic force standing out from
    their surroundings by at least 20 % of the largest value (scipy.signal.find_peaks)."""
    x = dynamic(force)
    from scipy.signal import find_peaks
    peaks, _ = find_peaks(x, prominence=prominence * x.max())
    return int(peaks.size)


def impulse(t, force) -> float:
    """Force impulse: the time integral of the dynamic force over the run (N s)."""
    x = dynamic(force)
    return float(np.sum(0.5 * (x[1:] + x[:-1]) * np.diff(t)))


def speed(t, force_a, force_b, distance) -> float:
    """Pulse speed between two beads distance apart: distance over the difference of the
    times of the first pulse's peak at each."""
    return distance / (t[first_pulse(force_b)] - t[first_pulse(force_a)])


def first_rebound_leak(t, soft_energy, below_energy, top_contact, bottom_contact) -> float:
    """Energy leaked by the soft section at its first rebound: the energy that has reached
    the sections below it once the pulse, reflected at the soft section's bottom interface,
    is back at its top interface, as a fraction of the most energy the soft section held
    before then. The transit time across the section is the difference of the arrival
    times at its top and bottom interface contacts."""
    t_top, t_bottom = arrival_time(t, top_contact), arrival_time(t, bottom_contact)
    back = np.searchsorted(t, t_bottom + (t_bottom - t_top))
    return float(below_energy[back] / soft_energy[: back + 1].max())
