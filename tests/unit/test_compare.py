"""The cross-code comparison on synthetic signals with a known horizon and L2, and the
per-contact dump table turned into the contact matrix."""

import numpy as np
import pandas as pd
import pytest

from analysis.engines.lammps.dumps import contact_matrix
from analysis.errors import EngineError
from analysis.measure import compare

T = np.arange(0, 101) * 1e-6  # 101 samples, 1 us apart


def table(wall, top=None):
    return pd.DataFrame({"time_s": T, "wall_N": wall, "top_N": wall if top is None else top,
                         "energy_total_J": np.zeros_like(T)})


def pulse(height=2.0):
    return 1.0 + height * np.exp(-(((T - 5e-5) / 1e-5) ** 2))


def test_horizon_is_the_last_sample_that_agrees():
    reference = table(pulse())
    drift = np.where(np.arange(T.size) >= 60, 0.01, 0.0)  # 0.5 % of the 2 N peak from sample 60
    perturbed = table(pulse() + drift)
    assert compare.predictability_horizon(reference, perturbed) == pytest.approx(T[59])
    assert compare.predictability_horizon(reference, reference) == T[-1]


def test_a_departure_below_the_threshold_does_not_end_the_horizon():
    small = 0.5 * compare.DEPARTURE * 2.0  # half the threshold of the 2 N peak
    assert compare.predictability_horizon(table(pulse()), table(pulse() + small)) == T[-1]


def test_relative_l2_of_a_scaled_signal():
    # dynamic parts: b and 1.01 b -> ||0.01 b|| / ||b|| = 0.01
    assert compare.relative_l2(pulse(2.02), pulse(2.0)) == pytest.approx(0.01, rel=1e-9)


def test_compare_record():
    reference, lammps = table(pulse()), table(pulse(2.0 * (1 + 1e-3)))
    summary = {"scene": "s", "wall_clock_s": 1.0, "steps": 100, "timestep_s": 1e-8}
    result = compare.compare(lammps, reference, reference, summary, summary)
    assert not result["chaotic"] and result["predictability_horizon_s"] == T[-1]
    assert result["wall_peak_relative_difference"] == pytest.approx(1e-3, rel=1e-6)
    assert result["wall_peak_agrees"]  # 1e-3 < PEAK_TOLERANCE
    assert result["relative_l2"]["wall_N"] == pytest.approx(1e-3, rel=1e-6)


def test_compare_refuses_different_sampling():
    shifted = table(pulse())
    shifted["time_s"] = T + 1e-7
    with pytest.raises(ValueError, match="same times"):
        compare.compare(shifted, table(pulse()), table(pulse()), {}, {})


def test_contact_matrix_joins_unordered_rows_on_atom_ids():
    rows = pd.DataFrame({"step": [0, 10, 10, 0], "atom_1": [2, 3, 1, 1],
                         "atom_2": [1, 2, 2, 2], "force_N": [0.5, 3.0, 2.0, 0.5]})
    matrix = contact_matrix(rows, np.array([0, 10]), n_bodies=3)
    # contact c joins atoms c+1 and c+2; a contact not listed carries 0
    np.testing.assert_array_equal(matrix, [[0.5, 0.0], [2.0, 3.0]])


def test_contact_matrix_refuses_a_contact_between_non_neighbours():
    rows = pd.DataFrame({"step": [0], "atom_1": [1], "atom_2": [3], "force_N": [1.0]})
    with pytest.raises(EngineError, match="not neighbours"):
        contact_matrix(rows, np.array([0]), n_bodies=3)


def test_relative_difference_of_wall_peaks_that_never_rose():
    """A pulse that never reaches the wall gives both engines a wall peak of 0: they agree
    (0), where a division by the reference's peak would fail."""
    assert compare.relative_difference(0.0, 0.0) == 0.0
    assert compare.relative_difference(1.0, 0.0) == float("inf")
    assert compare.relative_difference(1.5, 2.0) == 0.25  # |a - b| / |b|, exact in binary
