"""The algorithm-selection report (thesis Tables 11–13) over a small fake multirun of real tiny runs."""

import csv
import json
import shutil

import pytest

from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.pipeline import run
from nrnh_torchrl.evaluation.metrics import wilson_interval
from nrnh_torchrl.spherenav.algo_selection import algo_selection_report, find_runs, main
from tests.conftest import TINY, compose_cfg

CONTROLLED = ["+experiment=algo_selection", *TINY, "env=spherenav_controlled_static", "logger=none",
              "algo.fast_losses=false", "algo.batch_size=32"]
SHORT = ["env_params={max_steps:30}"]


@pytest.fixture(scope="module")
def multirun(tmp_path_factory):
    """SAC seeds 1–2 and TD3 seed 1, 300 frames each, as a Hydra multirun would lay them out."""
    root = tmp_path_factory.mktemp("multirun")
    for k, (algo, seed) in enumerate((("sac", 1), ("sac", 2), ("td3", 1))):
        run(compose_cfg([*CONTROLLED, f"algo={algo}", f"seed={seed}"]), run_dir=root / f"{k}_{algo}_s{seed}")
    return root


def test_report_tables_and_csv(multirun):
    paths = algo_selection_report(multirun, episodes=3, workers=1, extra=SHORT)
    with open(paths["csv"]) as fh:
        rows = list(csv.DictReader(fh))
    # 3 runs x (1 trained-env configuration + 4 unseen scenes), each with its true n and Wilson interval
    assert len(rows) == 15
    assert sorted({(r["algo"], r["seed"]) for r in rows}) == [("sac", "1"), ("sac", "2"), ("td3", "1")]
    assert [r["id"] for r in rows if r["suite"] == "unseen" and r["algo"] == "td3"] == ["UA", "UB", "UC", "UD"]
    for r in rows:
        k = round(float(r["success_rate"]) * 3)
        assert int(r["n"]) == 3
        assert (float(r["success_lo"]), float(r["success_hi"])) == pytest.approx(wilson_interval(k, 3))
    md = paths["markdown"].read_text()
    assert "### Table 11: `spherenav_controlled_static`" in md
    assert "### Table 13: unseen scenes, agents trained on `spherenav_controlled_static`" in md
    # the thesis's columns: Table 11 SAC reward, and Table 13's mean over the four scenes (0.6825 / 0.1975)
    assert "317.25" in md and "| 0.682 |" in md and "0.198" in md
    # SAC cells: mean over the two seeds, then each seed's value
    sac = [r for r in rows if r["algo"] == "sac" and r["suite"] == "trained_env"]
    returns = [float(r["mean_return"]) for r in sac]
    assert f"{sum(returns) / 2:.2f} ({returns[0]:.2f} / {returns[1]:.2f})" in md
    wins = sum(round(float(r["success_rate"]) * 3) for r in sac)
    lo, hi = wilson_interval(wins, 6)
    assert f"{wins}/6 [{lo:.3f}, {hi:.3f}]" in md


def test_results_are_reused_and_redone_when_the_request_changes(multirun):
    algo_selection_report(multirun, episodes=3, workers=1, extra=SHORT)
    results = next(multirun.glob("0_*")) / "eval" / "unseen" / "results.json"
    stamp = results.stat().st_mtime_ns
    algo_selection_report(multirun, episodes=3, workers=1, extra=SHORT)
    assert results.stat().st_mtime_ns == stamp
    algo_selection_report(multirun, episodes=2, workers=1, extra=SHORT)
    assert json.loads(results.read_text())["episodes"] == 2


def test_duplicate_setting_and_empty_folder_fail_clearly(multirun, tmp_path, capsys):
    copy = tmp_path / "copy"
    shutil.copytree(multirun, copy)
    shutil.copytree(next(copy.glob("0_*")), copy / "again")
    with pytest.raises(ConfigError, match="two runs of env=spherenav_controlled_static algo=sac seed=1"):
        find_runs(copy)
    (tmp_path / "empty").mkdir()
    assert main([str(tmp_path / "empty")]) == 2
    assert "no finished training runs" in capsys.readouterr().err


def test_report_on_shipped_agents_keeps_their_results_below_the_folder(tmp_path, capsys):
    agent = "zoo:algo_td3_static_s1"
    paths = algo_selection_report(tmp_path, episodes=2, workers=1, extra=SHORT, agents=[agent])
    results = tmp_path / "algo_td3_static_s1" / "eval" / "unseen" / "results.json"
    assert json.loads(results.read_text())["checkpoint"] == agent
    assert not (results.parent / "trajectories").exists()  # a kept folder holds the rates, not the paths
    with open(paths["csv"]) as fh:
        rows = list(csv.DictReader(fh))
    assert {(r["algo"], r["seed"], r["run_dir"]) for r in rows} == {("td3", "1", agent)}
    assert "### Table 11: `spherenav_controlled_static`" in paths["markdown"].read_text()
    stamp = results.stat().st_mtime_ns
    algo_selection_report(tmp_path, episodes=2, workers=1, extra=SHORT, agents=[agent])  # reused, not redone
    assert results.stat().st_mtime_ns == stamp
    assert main([str(tmp_path), "--agents", "zoo:nope"]) == 2
    assert "algo_td3_static_s1" in capsys.readouterr().err  # the known names
    assert main([str(tmp_path), "--agents", "runs/x"]) == 2
    assert "allowed: zoo:<name>" in capsys.readouterr().err
