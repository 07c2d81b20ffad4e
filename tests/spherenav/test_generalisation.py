"""The generalisation tables over seeds: each seed's suite result, the seed statistics and the verdicts, and the
tables rebuilt from the kept results alone."""

import json

import pytest

from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.core.pipeline import run
from nrnh_torchrl.evaluation.metrics import wilson_interval
from nrnh_torchrl.spherenav.generalisation import aggregate, main, run_table, verdict, write_table
from tests.conftest import TINY, compose_cfg

SHORT = ["episodes=3", "env_params={max_steps:30}", "workers=1"]


@pytest.fixture(scope="module")
def agents(tmp_path_factory):
    """Two 300-frame SAC agents (seeds 1, 2) on the curriculum observation layout of the stage-5 suites."""
    dirs = []
    for seed in (1, 2):
        run_dir = tmp_path_factory.mktemp(f"agent{seed}")
        run(compose_cfg(TINY + ["env=spherenav_stage1", "reward=spherenav_curriculum", "logger=none", f"seed={seed}"]),
            run_dir=run_dir)
        dirs.append(str(run_dir))
    return dirs


def test_zero_shot_over_seeds(agents, tmp_path):
    results = run_table("zero_shot", agents, tmp_path, ["only=[ZS-A1,ZS-M1]", *SHORT])
    assert [r["agent_seed"] for r in results] == [1, 2]
    agg = aggregate(results)
    assert agg["seeds"] == ["1", "2"] and [r["id"] for r in agg["configurations"]] == ["ZS-A1", "ZS-M1"]
    for row, per in zip(agg["configurations"], zip(*(r["configurations"] for r in results), strict=True),
                        strict=True):
        rates = [c["success_rate"] for c in per]
        assert [s["success_rate"] for s in row["per_seed"]] == rates
        assert row["mean"] == pytest.approx(sum(rates) / 2) and row["n"] == 6
        k = round(row["pooled"] * 6)
        assert row["pooled_ci"] == pytest.approx(list(wilson_interval(k, 6)))
        assert row["mean_ci"][0] <= row["mean"] <= row["mean_ci"][1]
        assert row["thesis_n"] == 200 and row["thesis"]["success_rate"] in (0.52, 0.97)
        assert row["verdict"] in ("above", "level", "below")
    js, md = write_table(tmp_path, "zero_shot")
    text = md.read_text()
    assert "| ZS-A1 |" in text and "0.520 (200)" in text and json.loads(js.read_text())["suite"] == "zero_shot"
    # the table is rebuilt from the kept results alone
    md.unlink()
    assert main(["zero_shot", "--from-results", "--out", str(tmp_path)]) == 0 and md.read_text() == text
    # options and evaluate.py overrides may come in any order, as the module's usage line writes them
    assert main(["zero_shot", "--out", str(tmp_path), "episodes=3", "--from-results"]) == 0


def test_stress_sweep_reports_the_regions_per_axis(agents, tmp_path):
    only = "only=[ST-SZ-10,ST-SZ-25,ST-SZ-50,ST-SPD-1.20,ST-SPD-3.00]"
    agg = aggregate(run_table("stress_sweep", agents, tmp_path, [only, *SHORT]))
    axes = {a["axis"]: a for a in agg["axes"]}
    assert set(axes) == {"arena_size", "dynamic_speed"} or len(axes) == 2
    for a in agg["axes"]:
        assert set(a["ours"]) == {"stable", "cliff", "breakdown"} and a["thesis"]


def test_warm_up_over_seeds_reports_before_and_after(agents, tmp_path):
    overrides = ["only=[WU-D]", "suite.gradient_steps=10", "suite.frames_per_batch=10", "suite.fill_frames=20",
                 "suite.replay_start=filled", *SHORT]
    agg = aggregate(run_table("warm_up", agents, tmp_path, overrides))
    (row,) = agg["configurations"]
    assert row["before"]["n"] == row["after"]["n"] == 6 and len(row["fine_tune_s"]) == 2
    assert row["verdict_before"] in ("above", "level", "below")


def test_verdict_compares_the_intervals():
    assert verdict([0.9, 0.99], 0.52, 200) == "above"
    assert verdict([0.1, 0.3], 0.52, 200) == "below"
    assert verdict([0.45, 0.60], 0.52, 200) == "level"
    assert verdict([0.6, 0.7], 0.52, None, [0.451, 0.588]) == "above"
    assert verdict([0.6, 0.7], None, 200) == "—"


def test_bad_input_is_one_clear_error(tmp_path):
    with pytest.raises(ConfigError, match="--agents is empty"):
        run_table("zero_shot", [], tmp_path)
    with pytest.raises(ConfigError, match="table='nope' is invalid"):
        run_table("nope", ["zoo:x"], tmp_path)
    with pytest.raises(CheckpointError, match="no zero_shot results"):
        write_table(tmp_path, "zero_shot")
