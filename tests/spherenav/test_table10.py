"""The Table 10 report (thesis §4.2) over real tiny runs: DDPG on the refined env, TD3 on the final one."""

import csv

import pytest

from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.pipeline import run
from nrnh_torchrl.evaluation.metrics import wilson_interval
from nrnh_torchrl.spherenav.table10 import main, table10_report
from tests.conftest import TINY, compose_cfg

BASE = [*TINY, "logger=none", "algo.batch_size=32"]
SHORT = ["env_params={max_steps:30}"]


@pytest.fixture(scope="module")
def runs_dir(tmp_path_factory):
    """DDPG seeds 1-2 on the refined env and TD3 seed 1 on the final env, laid out as two sweeps."""
    root = tmp_path_factory.mktemp("table10")
    for env, algo, seed in (("spherenav_refined", "ddpg", 1), ("spherenav_refined", "ddpg", 2),
                            ("spherenav_final", "td3", 1)):
        run(compose_cfg([*BASE, f"env={env}", f"algo={algo}", f"seed={seed}"]),
            run_dir=root / env.split("_")[1] / f"{algo}_s{seed}")
    return root


def test_rows_in_table_order_with_the_thesis_beside_and_a_verdict(runs_dir):
    paths = table10_report(runs_dir, episodes=3, workers=1, extra=SHORT)
    with open(paths["csv"]) as fh:
        rows = list(csv.DictReader(fh))
    assert [(r["env"], r["algo"], r["seed"]) for r in rows] == [
        ("spherenav_refined", "ddpg", "1"), ("spherenav_refined", "ddpg", "2"), ("spherenav_final", "td3", "1")]
    md = paths["markdown"].read_text()
    lines = [line for line in md.splitlines() if line.startswith("| Refined") or line.startswith("| Final")]
    assert [line.split(" | ")[1] for line in lines] == ["DDPG", "TD3"]
    # the thesis's Table 10 values: DDPG SR 50.5 %, reward -6262, 861 steps; TD3 135.99 and 3.79 m
    assert "0.505" in lines[0] and "-6262.00" in lines[0] and "861.0 steps" in lines[0]
    assert "135.99" in lines[1] and "3.79 m" in lines[1]
    ddpg = rows[:2]
    wins = sum(round(float(r["success_rate"]) * 3) for r in ddpg)
    lo, hi = wilson_interval(wins, 6)
    assert f"{wins}/6 [{lo:.3f}, {hi:.3f}]" in lines[0]
    expected = "level" if lo <= 0.505 <= hi else ("above" if lo > 0.505 else "below")
    assert {r["verdict"] for r in ddpg} == {expected}


def test_a_run_that_is_no_table_10_row_is_refused(runs_dir, tmp_path):
    import shutil

    shutil.copytree(runs_dir, tmp_path / "runs")
    run(compose_cfg([*BASE, "env=spherenav_final", "algo=ddpg"]), run_dir=tmp_path / "runs" / "final" / "ddpg_s1")
    with pytest.raises(ConfigError, match=r"env=spherenav_final algo=ddpg .* not a Table 10 row; Table 10 has: "
                                          r"env=spherenav_refined algo=ddpg, env=spherenav_final algo=td3"):
        table10_report(tmp_path / "runs", episodes=3, workers=1, extra=SHORT)


def test_a_missing_folder_is_one_line_exit_2(tmp_path, capsys):
    assert main([str(tmp_path / "nope")]) == 2
    assert "does not exist" in capsys.readouterr().err
