"""IQM and bootstrap intervals on known data; the stress-axis region rule."""

import numpy as np
import pytest

from nrnh_torchrl.evaluation.stats import bootstrap_ci, iqm
from nrnh_torchrl.evaluation.stress_regions import axis_regions


def test_iqm_known_values_and_scipy():
    assert iqm([1, 2, 3, 4, 5, 6, 7, 8]) == pytest.approx(4.5)  # drops 1, 2 and 7, 8
    assert iqm([0.9, 0.1, 0.8]) == pytest.approx(0.6)  # n = 3: nothing trimmed
    assert iqm([0.0, 0.95, 0.96, 0.97, 100.0]) == pytest.approx(0.96)  # robust to the outliers
    with pytest.raises(ValueError):
        iqm([])


def test_iqm_is_scipys_quarter_trimmed_mean():
    sps = pytest.importorskip("scipy.stats")
    rng = np.random.default_rng(1)
    for n in (4, 7, 10, 13):
        x = rng.normal(size=n)
        assert iqm(x) == pytest.approx(sps.trim_mean(x, 0.25))


def test_bootstrap_of_constant_data_is_a_point():
    assert bootstrap_ci([0.8, 0.8, 0.8]) == pytest.approx((0.8, 0.8))


def test_bootstrap_mean_matches_the_normal_interval_on_a_large_sample():
    x = np.random.default_rng(0).normal(10.0, 2.0, size=400)
    lo, hi = bootstrap_ci(x, resamples=4000)
    half = 1.96 * x.std() / np.sqrt(x.size)
    assert lo == pytest.approx(x.mean() - half, abs=0.05) and hi == pytest.approx(x.mean() + half, abs=0.05)


def test_bootstrap_is_reproducible_and_contains_the_statistic():
    x = [0.2, 0.9, 0.95, 0.97]
    a, b = bootstrap_ci(x, statistic=iqm, resamples=2000), bootstrap_ci(x, statistic=iqm, resamples=2000)
    assert a == b and a[0] <= iqm(x) <= a[1]
    assert bootstrap_ci(x, confidence=0.5, resamples=2000)[1] - bootstrap_ci(x, confidence=0.5, resamples=2000)[0] < (
        bootstrap_ci(x, resamples=2000)[1] - bootstrap_ci(x, resamples=2000)[0])
    with pytest.raises(ValueError, match="confidence"):
        bootstrap_ci(x, confidence=1.0)


def test_axis_regions_on_the_thesis_arena_sweep():
    # thesis §4.7.4: SR 0.18, 0.70, 0.98, 0.86, 0.36 at 10, 25, 50, 70, 100 m; training 50 m
    reg = axis_regions([10, 25, 50, 70, 100], [0.18, 0.70, 0.98, 0.86, 0.36], training_value=50)
    assert reg == {"stable": [50], "cliff": [25, 70], "breakdown": [10, 100]}
    # speed sweep: flat apart from a dip to 0.96 (within 0.05 of 0.98), so all stable, no cliff
    reg = axis_regions([1.2, 1.5, 1.8, 2.2, 3.0], [0.98, 0.98, 0.98, 0.96, 0.98], training_value=1.2)
    assert reg == {"stable": [1.2, 1.5, 1.8, 2.2, 3.0], "cliff": [], "breakdown": []}
    # a tighter tolerance makes 2.20 the cliff, as Table 18 reads it
    speeds, srs = [1.2, 1.5, 1.8, 2.2, 3.0], [0.98, 0.98, 0.98, 0.96, 0.98]
    assert axis_regions(speeds, srs, 1.2, stable_drop=0.01)["cliff"] == [2.2]
    # training value 4 is not swept: the nearest value (3) is the reference
    assert axis_regions([3, 5, 7], [0.9, 0.95, 0.6], 4)["cliff"] == [7]
    # a policy that fails everywhere has no stable region and no cliff, only breakdown
    assert axis_regions([3, 5, 7], [0.0, 0.0, 0.1], 4) == {"stable": [], "cliff": [], "breakdown": [3, 5, 7]}
