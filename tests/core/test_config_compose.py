"""Every config option composes, and bad values fail at start-up with one clear line."""

from pathlib import Path

import pytest
from hydra.errors import ConfigCompositionException
from omegaconf import OmegaConf

from nrnh_torchrl.core.config_check import check_config
from nrnh_torchrl.core.errors import ConfigError
from tests.conftest import CONF, compose_cfg, run_train_subprocess


def options(group: str) -> list[str]:
    return sorted(p.stem for p in (CONF / group).glob("*.yaml"))


GROUP_OPTIONS = [(group, name) for group in ("env", "reward", "algo", "logger") for name in options(group)]


@pytest.mark.parametrize("group, name", GROUP_OPTIONS, ids=[f"{g}={n}" for g, n in GROUP_OPTIONS])
def test_every_option_of_every_group_composes(group, name):
    cfg = compose_cfg([f"{group}={name}"])
    check_config(OmegaConf.to_container(cfg, resolve=True))
    if group != "logger":
        assert cfg[group].name == name


@pytest.mark.parametrize("group", ["experiment", "pipeline", "phase"])
def test_presets_compose(group):
    for name in options(group):
        prefix = "+" if group == "experiment" else ""
        cfg = compose_cfg([f"{prefix}{group}={name}"])
        check_config(OmegaConf.to_container(cfg, resolve=True))


def test_expected_option_names_exist():
    envs = set(options("env"))
    for name in ["spherenav_baseline", "spherenav_final", "spherenav_controlled_static",
                 "spherenav_controlled_dynamic"] + [f"spherenav_stage{i}" for i in range(1, 7)]:
        assert name in envs
    rewards = set(options("reward"))
    for name in ["baseline", "refined", "final", "controlled", "curriculum"]:
        assert f"spherenav_{name}" in rewards
    assert {"sac", "td3", "ddpg"} <= set(options("algo"))
    assert {"wandb", "csv", "tensorboard", "none"} <= set(options("logger"))


def test_unknown_group_value_lists_choices():
    with pytest.raises(ConfigCompositionException, match="sac"):
        compose_cfg(["algo=nope"])


def test_unknown_key_is_rejected():
    with pytest.raises(ConfigCompositionException, match="total_framez"):
        compose_cfg(["train.total_framez=10"])


@pytest.mark.parametrize(
    "override, message",
    [
        ("train.total_frames=-5", "train.total_frames=-5 is invalid; expected an integer >= 1"),
        ("train.total_frames=abc", "train.total_frames='abc' is invalid"),
        ("eval.episodes=0", "eval.episodes=0 is invalid"),
        ("algo.gamma=1.5", "algo.gamma=1.5 is invalid"),
        ("threads=zero", "threads='zero' is invalid"),
        ("reward.terms.safety=3", "reward.terms.safety=3 is invalid"),
    ],
)
def test_wrong_type_or_range_is_one_clear_line(override, message):
    cfg = OmegaConf.to_container(compose_cfg(["env=spherenav_final", override]), resolve=True)
    with pytest.raises(ConfigError) as info:
        check_config(cfg)
    assert message in str(info.value)
    assert "\n" not in str(info.value)


def test_train_py_prints_one_line_error_and_exits_2(tmp_path: Path):
    proc = run_train_subprocess(["train.total_frames=-1", "logger=none"], cwd=tmp_path, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines()[-1] == (
        "error: train.total_frames=-1 is invalid; expected an integer >= 1"
    )


@pytest.mark.parametrize("env", options("env"))
def test_each_env_brings_its_intended_reward_unless_one_is_chosen(env):
    cfg = compose_cfg([f"env={env}"])
    intended = cfg.env.get("intended_reward")
    if intended is not None:
        assert cfg.reward.name == intended
    chosen = compose_cfg([f"env={env}", "reward=spherenav_final", "reward.terms.safety.weight=0"])
    assert chosen.reward.name == "spherenav_final" and chosen.reward.terms.safety.weight == 0


def test_term_override_applies_to_the_env_default_reward():
    cfg = compose_cfg(["env=spherenav_stage1", "reward.terms.safety.weight=0"])
    assert cfg.reward.name == "spherenav_curriculum" and cfg.reward.terms.safety.weight == 0


@pytest.mark.parametrize("env", [n for n in options("env") if n.startswith("spherenav_")])
def test_spherenav_goal_metric_is_a_plain_override(env):
    # listed in every SphereNav env config, so no '+' is needed on the command line
    cfg = compose_cfg([f"env={env}", "env.params.goal_metric=safe_path", "env.params.path_cost=2.0"])
    assert (cfg.env.params.goal_metric, cfg.env.params.path_margin, cfg.env.params.path_cost) == ("safe_path", 0.9, 2.0)
