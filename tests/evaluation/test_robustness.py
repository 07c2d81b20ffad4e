"""``suite=robustness``: graded perturbations on one set of episodes, and where success falls below 90 % / 50 % of
the unperturbed rate."""

from __future__ import annotations

import json

import pytest
from omegaconf import OmegaConf

from nrnh_torchrl.core.envs import gym_kwargs, make_gym_env
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.compose import evaluate_config
from nrnh_torchrl.evaluation.robustness import falls_below
from nrnh_torchrl.evaluation.suite_run import run_suite
from nrnh_torchrl.evaluation.suites import expand_suite
from tests.conftest import compose_cfg, run_train_subprocess

STAGE4 = {"name": "spherenav_stage4", "id": "SphereNav-v0", "params": {"preset": "stage4"}}


def test_falls_below_walks_up_from_the_unperturbed_rate():
    strengths, success = [0.0, 0.05, 0.1, 0.2], [0.96, 0.90, 0.80, 0.40]
    assert falls_below(strengths, success, 0.9) == 0.1  # 0.80 < 0.864
    assert falls_below(strengths, success, 0.5) == 0.2  # 0.40 < 0.48
    assert falls_below(strengths, [0.9, 0.9, 0.9, 0.9], 0.9) is None
    assert falls_below([0.2, 0.0, 0.1], [0.1, 1.0, 0.95], 0.5) == 0.2  # sorted by strength first
    with pytest.raises(ValueError, match="one success rate per strength"):
        falls_below([0.0, 0.1], [1.0], 0.9)


def test_every_configuration_replays_the_same_episodes_with_its_own_perturbation():
    suite = expand_suite(evaluate_config("robustness")["suite"], 3, checkpoint_env=STAGE4)
    assert len({e.seed for e in suite.entries}) == 1
    by_id = {e.id: e for e in suite.entries}
    assert by_id["RB-LN-0.00"].env["params"]["perturb"] == {"lidar_noise_m": 0.0}
    assert by_id["RB-AD-2"].env["params"]["perturb"] == {"action_delay_steps": 2}
    assert by_id["RB-HW"].env["params"]["perturb"] == {"lidar_noise_m": 0.05, "lidar_dropout": 0.1,
                                                       "action_delay_steps": 2}
    assert by_id["RB-MS-0.50"].env["params"]["preset"] == "stage4"  # the checkpoint's own env underneath


def test_an_agent_trained_under_randomisation_is_measured_without_it():
    trained = {**STAGE4, "params": {"preset": "stage4", "perturb": {"mass_rel": 0.3, "lidar_noise_m": 0.05}}}
    suite = expand_suite(evaluate_config("robustness")["suite"], 3, checkpoint_env=trained)
    ref = next(e for e in suite.entries if e.id == "RB-LD-0.00")
    assert ref.env["params"]["perturb"] == {"lidar_dropout": 0.0}  # the suite's perturbation replaces training's


def test_robustness_suite_runs_on_a_shipped_agent(tmp_path):
    only = "[RB-LN-0.00,RB-LN-0.20,RB-AD-4,RB-HW]"
    cfg = evaluate_config("robustness", ["checkpoint=zoo:curriculum_s1_stage4", "episodes=3", "workers=1",
                                         f"only={only}", "plots=false", "trajectories=false"])
    result = run_suite(cfg, tmp_path)
    rows = {r["id"]: r for r in result["configurations"]}
    assert set(rows) == {"RB-LN-0.00", "RB-LN-0.20", "RB-AD-4", "RB-HW"}
    assert all(r["n"] == 3 for r in rows.values())
    # same episodes: the unperturbed row and a perturbed one start from the same seeds
    assert len({r["seed"] for r in rows.values()}) == 1
    report = (tmp_path / "report.md").read_text()
    assert "## Robustness by perturbation axis" in report and "Lidar range noise σ" in report
    assert json.loads((tmp_path / "results.json").read_text())["settings"]["same_episodes"] is True


def test_inactive_perturbations_never_reach_an_env_that_cannot_read_them():
    pendulum = {"name": "gym_pendulum", "id": "Pendulum-v1", "params": {"perturb": {"lidar_noise_m": 0.0}}}
    assert "perturb" not in gym_kwargs(pendulum, None)
    make_gym_env(pendulum, None).close()
    bad = {"name": "spherenav_stage1", "id": "SphereNav-v0",
           "params": {"preset": "stage1", "perturb": {"lidar_noise_m": -1.0}}}
    with pytest.raises(ConfigError, match=r"perturb\.lidar_noise_m=-1\.0 is invalid"):
        make_gym_env(bad, None)


def test_the_randomisation_preset_composes_under_env_params():
    cfg = compose_cfg(["env=spherenav_stage1", "+perturb=domain_randomisation"])
    perturb = OmegaConf.to_container(cfg.env.params.perturb)
    assert perturb["lidar_noise_m"] == 0.05 and perturb["mass_rel"] == 0.3
    assert "perturb" not in cfg  # it lives in the env's params only


def test_a_bad_perturbation_on_the_command_line_is_one_line_and_exit_2(tmp_path):
    out = run_train_subprocess(["env=spherenav_stage1", "+env.params.perturb={action_delay_steps: -1}",
                                "logger=csv", "train.total_frames=100"], tmp_path, timeout=120)
    assert out.returncode == 2, out.stderr
    last = out.stderr.strip().splitlines()[-1]
    assert "perturb.action_delay_steps=-1 is invalid; allowed: an integer >= 0" in last
