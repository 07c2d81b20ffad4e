import math

import pytest

from nrnh_torchrl.evaluation.metrics import Episode, pooled_successes, summarize, wilson_interval


def test_wilson_known_values():
    # reference values of the 95 % Wilson score interval
    lo, hi = wilson_interval(5, 10)
    assert lo == pytest.approx(0.2366, abs=1e-4) and hi == pytest.approx(0.7634, abs=1e-4)
    lo, hi = wilson_interval(0, 10)
    assert lo == 0.0 and hi == pytest.approx(0.2775, abs=1e-4)
    lo, hi = wilson_interval(100, 100)
    assert hi == 1.0 and lo == pytest.approx(0.9630, abs=1e-4)


def test_wilson_edges_are_exact():
    for n in (1, 7, 100, 210):
        assert wilson_interval(0, n)[0] == 0.0
        assert wilson_interval(n, n)[1] == 1.0


def test_wilson_narrows_with_n_and_contains_p():
    widths = []
    for n in (10, 100, 1000):
        lo, hi = wilson_interval(int(0.3 * n), n)
        assert lo < 0.3 < hi
        widths.append(hi - lo)
    assert widths[0] > widths[1] > widths[2]


def test_wilson_rejects_bad_counts():
    with pytest.raises(ValueError, match="successes"):
        wilson_interval(11, 10)


def test_pooled_successes_sums_counts_not_rates():
    # 0.9 of 200 and 0.5 of 10: pooled 185/210, not the mean of the rates (0.7)
    rows = [{"success_rate": 0.9, "n": 200, "collision_rate": 0.05},
            {"success_rate": 0.5, "n": 10, "collision_rate": 0.3}]
    k, n, lo, hi = pooled_successes(rows)
    assert (k, n) == (185, 210) and (lo, hi) == wilson_interval(185, 210)
    assert pooled_successes(rows, "collision_rate")[:2] == (13, 210)
    assert pooled_successes([]) == (0, 0, 0.0, 1.0)


def test_summarize_rates_and_terms():
    eps = [
        Episode(ret=10.0, length=5, outcome="success", terms={"a": 1.0}),
        Episode(ret=-2.0, length=3, outcome="collision", terms={"a": 3.0}),
        Episode(ret=0.0, length=9, outcome="timeout", terms={"a": 2.0}),
        Episode(ret=4.0, length=7, outcome="success", terms={"a": 0.0}),
    ]
    s = summarize(eps)
    assert s["n"] == 4
    assert s["success_rate"] == 0.5 and s["collision_rate"] == 0.25 and s["timeout_rate"] == 0.25
    assert s["success_ci"] == list(wilson_interval(2, 4))
    assert s["mean_return"] == 3.0 and s["mean_length"] == 6.0
    assert s["std_return"] == pytest.approx(math.sqrt((49 + 25 + 9 + 1) / 4))
    assert s["mean_reward_terms"] == {"a": 1.5}
