"""Statistics over seeds: the interquartile mean and percentile-bootstrap confidence intervals.

With a handful of seeds per setting, the spread between seeds, not the episodes within one, dominates the
uncertainty; the bootstrap resamples seeds. The IQM (the mean of the middle half, trimming 25 % at each end,
as scipy.stats.trim_mean(x, 0.25) does) is robust to one outlying seed.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence

import numpy as np


def mean_or_none(values: Iterable[float | None]) -> float | None:
    """The mean, or None when there are no values or one is missing (a report cell shows '–')."""
    vals = list(values)
    return None if not vals or None in vals else sum(vals) / len(vals)


def iqm(values: Sequence[float]) -> float:
    """Interquartile mean: sort, drop ⌊n/4⌋ values at each end, average the rest."""
    x = np.sort(np.asarray(values, dtype=np.float64))
    if x.size == 0:
        raise ValueError("iqm of no values")
    cut = x.size // 4
    return float(x[cut: x.size - cut].mean())


def bootstrap_ci(
    values: Sequence[float],
    statistic: Callable[[np.ndarray], float] = np.mean,
    confidence: float = 0.95,
    resamples: int = 10_000,
    seed: int = 0,
) -> tuple[float, float]:
    """Percentile bootstrap interval of ``statistic`` over ``values`` (resampled with replacement)."""
    x = np.asarray(values, dtype=np.float64)
    if x.size == 0:
        raise ValueError("bootstrap of no values")
    if not 0 < confidence < 1:
        raise ValueError(f"confidence={confidence!r} is invalid; allowed: a number in (0, 1)")
    rng = np.random.default_rng(seed)
    samples = x[rng.integers(0, x.size, size=(resamples, x.size))]
    stats = np.array([statistic(s) for s in samples])
    alpha = (1 - confidence) / 2
    lo, hi = np.quantile(stats, [alpha, 1 - alpha])
    return float(lo), float(hi)
