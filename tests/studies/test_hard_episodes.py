"""Failure counts per fresh episode across re-tested runs, against independence (evaluation/hard_episodes.py)."""

import csv
import itertools

import numpy as np
import pytest

from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.studies.hard_episodes import analyse, collect, hard_episodes_report, main, poisson_binomial
from tests.studies.test_retest_paired import _run


def test_poisson_binomial_matches_enumeration():
    p = [0.1, 0.5, 0.25, 0.8]
    brute = np.zeros(5)
    for events in itertools.product([0, 1], repeat=4):
        brute[sum(events)] += np.prod([q if e else 1 - q for q, e in zip(p, events)])
    np.testing.assert_allclose(poisson_binomial(p), brute)
    np.testing.assert_allclose(poisson_binomial([0.3] * 3), [0.343, 0.441, 0.189, 0.027])


def test_shared_failures_stand_out_against_independence(tmp_path):
    # three runs fail the same two of 8 episodes (plus one of their own): episodes 0 and 1 are hard
    for root, seed, outcomes in (("a", 1, "ttsssssc"), ("a", 2, "ctssssss"), ("b", 1, "tcsstsss")):
        _run(tmp_path / root, f"s{seed}", seed, {100: "ssssssss", 200: outcomes}, final=200)
    runs = collect([tmp_path / "a", tmp_path / "b"])
    assert [label for label, _, _ in runs] == ["a/s1@200", "a/s2@200", "b/s1@200"]
    result = analyse(runs, top=3)
    assert [h["observed"] for h in result["histogram"]] == [4, 2, 0, 2]
    rates = [3 / 8, 2 / 8, 3 / 8]
    np.testing.assert_allclose([h["expected"] for h in result["histogram"]], 8 * poisson_binomial(rates))
    assert result["at_least_half"] == {"runs": 2, "observed": 2, "expected": pytest.approx(8 * sum(
        poisson_binomial(rates)[2:]))}
    assert [(h["index"], h["failed_by"]) for h in result["hardest"]] == [(0, 3), (1, 3), (4, 1)]
    assert result["hardest"][0]["kinds"] == {"timeout": 2, "collision": 1}
    assert result["hardest"][2]["runs"] == ["b/s1@200"]
    # an earlier checkpoint selects other re-tests: nothing failed there
    assert analyse(collect([tmp_path / "a"], "100"))["never_failed"] == 8


def test_report_files_cli_and_refusals(tmp_path, capsys):
    _run(tmp_path / "a", "s1", 1, {50: "st"}, final=50)
    _run(tmp_path / "a", "s2", 2, {50: "tt"}, final=50)
    paths = hard_episodes_report([tmp_path / "a"], out_dir=tmp_path / "out")
    with open(paths["csv"]) as fh:
        rows = list(csv.DictReader(fh))
    assert [(r["kind"], r["failed_by"], r["observed"]) for r in rows[:3]] == [
        ("histogram", "0", "0"), ("histogram", "1", "1"), ("histogram", "2", "1")]
    assert "Episodes failed by at least 1 of them: **2**" in paths["markdown"].read_text()
    assert main([str(tmp_path / "a")]) == 0 and (tmp_path / "a" / "hard_episodes.md").is_file()
    _run(tmp_path / "c", "s1", 1, {50: "sss"}, final=50)  # other episodes: 3 instead of 2
    with pytest.raises(ConfigError, match="did not run the same episodes"):
        collect([tmp_path / "a", tmp_path / "c"])
    with pytest.raises(ConfigError, match="need at least 2"):
        collect([tmp_path / "c"])
    with pytest.raises(ConfigError, match="--frames 'last' is invalid"):
        collect([tmp_path / "a"], "last")
    capsys.readouterr()
