"""Statistics over seeds (the interquartile mean, percentile-bootstrap intervals) and a paired test of two agents.

With a handful of seeds per setting, the spread between seeds, not the episodes within one, dominates the
uncertainty; the bootstrap resamples seeds. The IQM (the mean of the middle half, trimming 25 % at each end,
as scipy.stats.trim_mean(x, 0.25) does) is robust to one outlying seed.
"""

from __future__ import annotations

import math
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


def mcnemar_exact(only_a: int, only_b: int) -> float:
    """Two-sided exact McNemar p: a binomial(n = only_a + only_b, 1/2) test on the discordant pairs.

    With two agents run on the same episodes, only the episodes that one solved and the other did not say
    anything about which is better; 1.0 when there are none.
    """
    if only_a < 0 or only_b < 0:
        raise ValueError(f"discordant counts ({only_a}, {only_b}) are invalid; allowed: integers >= 0")
    n, k = only_a + only_b, min(only_a, only_b)
    if n == 0:
        return 1.0
    tail = sum(math.comb(n, i) for i in range(k + 1)) / 2.0**n
    return min(1.0, 2.0 * tail)
