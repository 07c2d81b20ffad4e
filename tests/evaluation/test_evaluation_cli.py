"""evaluate.py end to end on a tiny trained checkpoint: suites, workers, warm-up, trajectories and clear errors."""

import csv
import json
import shutil

import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.core.pipeline import run
from nrnh_torchrl.evaluation.suite_run import run_suite, run_suites
from nrnh_torchrl.evaluation.suites import configuration_seed
from nrnh_torchrl.evaluation.trajectories import load_trajectories
from nrnh_torchrl.spherenav.finetune import run_warm_up_task
from tests.conftest import TINY, compose_cfg, run_script_subprocess

SHORT = ["episodes=2", "env_params={max_steps:30}", "plots=false"]


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """A 300-frame SAC run on the curriculum observation layout (the Stage-5 suites' layout)."""
    run_dir = tmp_path_factory.mktemp("train")
    run(compose_cfg(TINY + ["env=spherenav_stage1", "reward=spherenav_curriculum", "logger=none"]), run_dir=run_dir)
    return run_dir


def evaluate_in_process(overrides, out_dir):
    cfg = compose_cfg(overrides, config_name="evaluate")
    return run_suite(OmegaConf.to_container(cfg, resolve=True), out_dir, fine_tune=run_warm_up_task)


def test_zero_shot_cli_two_configs_two_workers(trained, tmp_path):
    out = tmp_path / "zs"
    proc = run_script_subprocess("evaluate.py", [f"checkpoint={trained}", "only=[ZS-A1,ZS-M1]", "episodes=2",
                                                 "workers=2", "env_params={max_steps:30}", f"hydra.run.dir={out}"],
                                 cwd=tmp_path, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    result = json.loads((out / "results.json").read_text())
    assert result["suite"] == "zero_shot" and result["workers"] == 2 and result["wall_time_s"] > 0
    assert result["checkpoint"].endswith("ckpt_0000000300.pt") and result["checkpoint_frames"] == 300
    rows = result["configurations"]
    assert [r["id"] for r in rows] == ["ZS-A1", "ZS-M1"]
    assert [r["seed"] for r in rows] == [configuration_seed(99, 0, 5), configuration_seed(99, 0, 7)]
    for r in rows:
        assert r["n"] == 2 and len(r["episodes"]) == 2
        assert r["success_rate"] + r["collision_rate"] + r["timeout_rate"] == pytest.approx(1.0)
        assert sum(r["failures"].values()) == round(2 * (1 - r["success_rate"]))
        trajs = load_trajectories(r["trajectories"])
        assert len(trajs) == 2
        for ep, t in zip(r["episodes"], trajs, strict=True):
            assert t.positions.shape == (ep["length"] + 1, 2)
            assert t.path_length == pytest.approx(ep["path_length"])
            dynamic, arena = {"ZS-A1": (2, 15.0), "ZS-M1": (4, 50.0)}[r["id"]]
            assert t.cylinders.shape == (ep["length"] + 1, dynamic, 2) and t.arena_size == arena
        # random starts: the two episodes of a configuration begin in different places
        assert not np.allclose(trajs[0].positions[0], trajs[1].positions[0])
    with open(out / "results.csv") as fh:
        assert [row["id"] for row in csv.DictReader(fh)] == ["ZS-A1", "ZS-M1"]
    report = (out / "report.md").read_text()
    assert "Table 16" in report and "| ZS-A1 | Arena | 2 |" in report and "0.520" in report
    assert {p.name for p in (out / "plots").iterdir()} >= {"success.png", "heatmap.png", "traj_ZS-A1.png"}

    # the same configurations in this process, one worker: identical episodes (seeds belong to configurations)
    single = evaluate_in_process([f"checkpoint={trained}", "only=[ZS-A1,ZS-M1]", "workers=1", *SHORT],
                                 tmp_path / "single")
    assert [[e["return"] for e in r["episodes"]] for r in single["configurations"]] == \
        [[e["return"] for e in r["episodes"]] for r in rows]


def test_stress_sweep_report_has_axis_summary(trained, tmp_path):
    result = evaluate_in_process(["suite=stress_sweep", f"checkpoint={trained}", "only=[ST-SZ-10,ST-SZ-50]",
                                  "workers=1", "trajectories=false", *SHORT], tmp_path / "st")
    assert result["episodes"] == 2 and [r["value"] for r in result["configurations"]] == [10.0, 50.0]
    assert all(r["trajectories"] is None for r in result["configurations"])
    report = (tmp_path / "st" / "report.md").read_text()
    assert "Stress sweep by axis (Table 18)" in report and "| Arena size | 10 – 50 |" in report
    assert "50 m only" in report  # the thesis's Table 18 beside ours


def test_suites_sharing_one_pool_give_each_suite_its_own_rows(trained, tmp_path):
    zs = ["suite=zero_shot", "only=[ZS-A1]", "trajectories=false"]
    st = ["suite=stress_sweep", "only=[ST-SZ-10]", "trajectories=false"]
    cfgs = [OmegaConf.to_container(compose_cfg([*o, f"checkpoint={trained}", "workers=1", *SHORT],
                                               config_name="evaluate"), resolve=True) for o in (st, zs)]
    shared = run_suites([(cfgs[0], tmp_path / "st"), (cfgs[1], tmp_path / "zs")])
    assert [r["suite"] for r in shared] == ["stress_sweep", "zero_shot"]
    assert shared[0]["wall_time_s"] == shared[1]["wall_time_s"]  # one pool
    alone = evaluate_in_process([*zs, f"checkpoint={trained}", "workers=1", *SHORT], tmp_path / "alone")
    assert [r["id"] for r in shared[1]["configurations"]] == ["ZS-A1"]
    assert [e["return"] for e in shared[1]["configurations"][0]["episodes"]] == \
        [e["return"] for e in alone["configurations"][0]["episodes"]]
    assert (tmp_path / "st" / "results.json").is_file() and (tmp_path / "zs" / "report.md").is_file()


def test_trained_env_suite_uses_the_checkpoints_env(trained, tmp_path):
    result = evaluate_in_process(["suite=trained_env", f"checkpoint={trained}", "workers=1", *SHORT], tmp_path / "te")
    (row,) = result["configurations"]
    assert row["id"] == "TRAINED" and row["seed"] == configuration_seed(99, 2, 0)
    assert load_trajectories(row["trajectories"])[0].arena_size == 10.0  # the stage-1 arena it was trained in


def test_critic_guided_actions_are_recorded_and_change_the_episodes(trained, tmp_path):
    overrides = ["suite=trained_env", f"checkpoint={trained}", "workers=1", *SHORT]
    mean = evaluate_in_process(overrides, tmp_path / "mean")
    guided = evaluate_in_process([*overrides, "action_selection.kind=critic"], tmp_path / "critic")
    assert mean["action_selection"]["kind"] == "mean" and guided["action_selection"]["kind"] == "critic"
    assert "critic-guided deterministic actions (best of 16" in (tmp_path / "critic" / "report.md").read_text()
    (m,), (g,) = mean["configurations"], guided["configurations"]
    assert [e["path_length"] for e in m["episodes"]] != [e["path_length"] for e in g["episodes"]]


def test_critic_guided_refuses_a_non_sac_checkpoint_before_evaluating_any_suite(trained, tmp_path):
    td3 = tmp_path / "td3"
    run(compose_cfg(TINY + ["env=spherenav_stage1", "reward=spherenav_curriculum", "logger=none", "algo=td3"]),
        run_dir=td3)
    jobs = [(OmegaConf.to_container(compose_cfg(["suite=trained_env", f"checkpoint={ckpt}", "workers=1",
                                                 "action_selection.kind=critic", *SHORT], config_name="evaluate"),
                                    resolve=True), tmp_path / name)
            for name, ckpt in (("sac_eval", trained), ("td3_eval", td3))]
    with pytest.raises(ConfigError, match=r"kind=critic needs a SAC checkpoint.*ckpt_0000000300.pt was trained "
                                          r"with algo=td3"):
        run_suites(jobs)
    assert not (tmp_path / "sac_eval" / "results.json").exists()


def test_warm_up_fine_tunes_and_reports_deltas(trained, tmp_path):
    result = evaluate_in_process(
        ["suite=warm_up", f"checkpoint={trained}", "only=[WU-D]", "workers=1", "suite.gradient_steps=20",
         "suite.frames_per_batch=10", "suite.replay_start=filled", "suite.fill_frames=30", *SHORT], tmp_path / "wu")
    (row,) = result["configurations"]
    ft = row["fine_tune"]
    assert ft["gradient_steps"] == 20 and ft["frames"] == 20 and ft["fill_frames"] == 30
    assert row["before"]["n"] == row["after"]["n"] == 2
    assert row["delta_success_rate"] == pytest.approx(row["after"]["success_rate"] - row["before"]["success_rate"])
    # the weights moved
    old = torch.load(sorted((trained / "checkpoints").glob("ckpt_*.pt"))[-1], weights_only=False)["learner"]["loss"]
    # the fine-tuned checkpoint is recorded relative to the suite's folder
    new = torch.load(tmp_path / "wu" / ft["checkpoint"], weights_only=False)["learner"]["loss"]
    actor = [k for k in old if "actor" in k and k.endswith("weight")][0]
    assert not torch.equal(old[actor], new[actor])
    # "before" is the zero-shot evaluation of ZS-D2, episode for episode
    zs = evaluate_in_process([f"checkpoint={trained}", "only=[ZS-D2]", "workers=1", "trajectories=false", *SHORT],
                             tmp_path / "zs")
    zero_shot_returns = [e["return"] for e in zs["configurations"][0]["episodes"]]
    assert [e["return"] for e in row["before"]["episodes"]] == zero_shot_returns
    assert "Table 17" in (tmp_path / "wu" / "report.md").read_text()


def test_missing_checkpoint_and_unknown_suite_fail_clearly(tmp_path):
    proc = run_script_subprocess("evaluate.py", [f"checkpoint={tmp_path / 'nope.pt'}"], cwd=tmp_path, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines()[-1] == f"error: checkpoint={tmp_path / 'nope.pt'}: no such checkpoint " \
        "file or run folder"
    proc = run_script_subprocess("evaluate.py", ["suite=bogus", "checkpoint=x"], cwd=tmp_path, timeout=120)
    assert proc.returncode != 0
    assert "Could not find 'suite/bogus'" in proc.stderr and "zero_shot" in proc.stderr
    with pytest.raises(CheckpointError, match="checkpoint=null"):
        evaluate_in_process(SHORT, tmp_path / "x")


def test_incompatible_env_and_folder_without_checkpoints(trained, tmp_path):
    with pytest.raises(CheckpointError, match=r"shape \(31,\); env 'spherenav_stage5:ZS-A1' gives shape \(19,\)"):
        evaluate_in_process([f"checkpoint={trained}", "only=[ZS-A1]", "env_params={lidar_rays:12}"], tmp_path / "a")
    with pytest.raises(CheckpointError, match="observation features"):
        evaluate_in_process([f"checkpoint={trained}", "only=[ZS-A1]",
                             "env_params={observation:[lidar,goal_rel,position,velocity,goal_dist]}"], tmp_path / "b")
    curriculum = tmp_path / "curriculum"
    shutil.copytree(trained / "checkpoints", curriculum / "stage5" / "checkpoints")
    with pytest.raises(CheckpointError, match="stage folders with checkpoints: stage5"):
        evaluate_in_process([f"checkpoint={curriculum}"], tmp_path / "c")


def test_another_robots_checkpoint_names_both_envs(tmp_path):
    """A UR3 DQN agent on a SphereNav suite: one line naming both envs and shapes, not a reward-term error."""
    run_dir = tmp_path / "ur3"
    ur3 = [a for a in TINY if not a.startswith(("env", "algo.hidden"))] + [
        "env=ur3_reach", "algo=dqn", "algo.hidden_sizes=[16,16]", "logger=none", "train.total_frames=200"]
    run(compose_cfg(ur3), run_dir=run_dir)
    expected = (r"is a UR3Reach-v0 agent \(env 'ur3_reach', observations of shape \(3,\)\); "
                r"env 'spherenav_stage5:ZS-D1' is SphereNav-v0 \(observations of shape \(31,\)\)")
    with pytest.raises(CheckpointError, match=expected):
        evaluate_in_process([f"checkpoint={run_dir}", "only=[ZS-D1]", *SHORT], tmp_path / "out")
