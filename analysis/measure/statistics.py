"""Statistics of samples of one quantity (an ensemble's realisations): its quantiles, and
whether two samples come from one distribution."""

import numpy as np

QUANTILES = (0.1, 0.5, 0.9)  # the range (10-90 %) and the median reported


def quantiles(samples) -> list[float]:
    return [float(q) for q in np.quantile(np.asarray(samples, dtype=float), QUANTILES)]


def two_sample(a, b) -> dict:
    """Whether two samples (LAMMPS', the reference's) come from one distribution: the
    p-values of the Mann-Whitney U and the Kolmogorov-Smirnov tests."""
    from scipy import stats
    return {"mann_whitney_p": float(stats.mannwhitneyu(a, b).pvalue),
            "kolmogorov_smirnov_p": float(stats.ks_2samp(a, b).pvalue),
            "n": [len(a), len(b)]}
