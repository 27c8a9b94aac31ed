"""Statistics of the lab's figures: 95 % intervals of rates and medians, quantiles.

- Rates (a sweep's success rate, a trial's survival): Wilson score interval of ``k``
  successes in ``n`` independent draws (:func:`wilson`).
- Medians and ratios pooled over plans: percentile bootstrap over the plans, seeded
  (same data, same interval): :func:`bootstrap_median`, :func:`bootstrap_ratio`
  (each resample draws whole plans, so values within a plan are never taken as
  independent).
- :func:`quantile` and :func:`mean` over the finite values (NaN when there are none).
"""

from __future__ import annotations

import math

import numpy as np

Z95 = 1.959963984540054
BOOTSTRAP_RESAMPLES = 2000
BOOTSTRAP_SEED = 0


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float, float]:
    """(rate, low, high) of ``k`` successes in ``n`` trials; NaN for ``n = 0``."""
    if n == 0:
        return math.nan, math.nan, math.nan
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return p, max(0.0, centre - half), min(1.0, centre + half)


def _resamples(n: int) -> np.ndarray:
    rng = np.random.default_rng(BOOTSTRAP_SEED)
    return rng.integers(0, n, size=(BOOTSTRAP_RESAMPLES, n))


def bootstrap_median(values) -> tuple[float, float, float]:
    """(median, low, high): the 2.5 / 97.5 percentiles of the bootstrap medians."""
    x = np.asarray([v for v in values if math.isfinite(v)], float)
    if x.size == 0:
        return math.nan, math.nan, math.nan
    medians = np.median(x[_resamples(x.size)], axis=1)
    return float(np.median(x)), float(np.percentile(medians, 2.5)), float(np.percentile(medians, 97.5))


def bootstrap_ratio(numerators, denominators) -> tuple[float, float, float]:
    """(sum num / sum den, low, high), resampling whole units (plans); NaN when den sums to 0."""
    num, den = np.asarray(numerators, float), np.asarray(denominators, float)
    if den.sum() == 0:
        return math.nan, math.nan, math.nan
    idx = _resamples(num.size)
    n_s, d_s = num[idx].sum(axis=1), den[idx].sum(axis=1)
    ratios = n_s[d_s > 0] / d_s[d_s > 0]
    return float(num.sum() / den.sum()), float(np.percentile(ratios, 2.5)), float(np.percentile(ratios, 97.5))


def quantile(values, p: float) -> float:
    """The ``p``-th percentile of the finite values, NaN when there are none."""
    finite = [v for v in values if math.isfinite(v)]
    return float(np.percentile(finite, p)) if finite else math.nan


def mean(values) -> float:
    """The mean of the finite values, NaN when there are none."""
    finite = [v for v in values if math.isfinite(v)]
    return float(np.mean(finite)) if finite else math.nan
