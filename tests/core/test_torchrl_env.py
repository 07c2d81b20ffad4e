"""The TorchRL wrapper around our gymnasium envs: specs, info keys, NaN actions, obs statistics."""

import functools

import pytest
import torch
from omegaconf import OmegaConf
from torchrl.envs import SerialEnv
from torchrl.envs.utils import check_env_specs

from nrnh_torchrl.core.envs import make_env, obs_normalizer, reward_term_names
from tests.conftest import CONF

STAGES = ["spherenav_stage1", "spherenav_stage6", "spherenav_baseline", "spherenav_controlled_dynamic"]


def env_cfg(name: str) -> dict:
    return OmegaConf.to_container(OmegaConf.load(CONF / "env" / f"{name}.yaml"))


def reward_cfg(name: str) -> dict:
    return OmegaConf.to_container(OmegaConf.load(CONF / "reward" / f"{name}.yaml"))


@pytest.mark.parametrize("name", STAGES)
def test_check_env_specs_alone(name):
    cfg = env_cfg(name)
    env = make_env(cfg, reward_cfg(cfg["intended_reward"]), seed=0, obs_norm={"enabled": True})
    try:
        check_env_specs(env)
        for key in ("success", "collision", "goal_distance", "min_lidar", "position", "episode_reward_terms"):
            assert key in env.observation_spec.keys()
        assert reward_term_names(env)
    finally:
        env.close()


def test_check_env_specs_serial_env_of_two():
    cfg = env_cfg("spherenav_stage1")
    factory = functools.partial(make_env, cfg, reward_cfg("spherenav_curriculum"), 0, {"enabled": True})
    env = SerialEnv(2, factory)
    try:
        check_env_specs(env)
    finally:
        env.close()


def test_nan_action_raises_clear_error():
    env = make_env(env_cfg("spherenav_stage1"), None, seed=0, obs_norm=None)
    try:
        td = env.reset()
        td["action"] = torch.tensor([float("nan"), 0.0])
        with pytest.raises(ValueError, match="non-finite"):
            env.step(td)
    finally:
        env.close()


def test_obs_norm_statistics_move_and_round_trip():
    env = make_env(env_cfg("spherenav_stage1"), None, seed=0, obs_norm={"enabled": True})
    try:
        norm = obs_normalizer(env)
        env.rollout(20)
        state = norm.state_dict()
        other = make_env(env_cfg("spherenav_stage1"), None, seed=1, obs_norm={"enabled": True})
        obs_normalizer(other).load_state_dict(state)
        loc_a, loc_b = norm._get_loc_scale()[0], obs_normalizer(other)._get_loc_scale()[0]
        assert torch.equal(loc_a["observation"], loc_b["observation"])
        assert loc_a["observation"].abs().sum() > 0
        other.close()
    finally:
        env.close()


def test_frozen_eval_norm_matches_training_statistics():
    """The cheap ObservationNorm of an eval env normalises exactly as the training env's frozen VecNormV2."""
    from nrnh_torchrl.core.envs import copy_obs_stats

    cfg = env_cfg("spherenav_stage1")
    train = make_env(cfg, None, seed=0, obs_norm={"enabled": True})
    train.rollout(40)
    fast = make_env(cfg, None, seed=5, obs_norm={"enabled": True}, frozen_norm=True)
    slow = make_env(cfg, None, seed=5, obs_norm={"enabled": True})
    try:
        copy_obs_stats(train, fast)
        copy_obs_stats(train, slow)
        a, b = fast.reset()["observation"], slow.reset()["observation"]
        assert torch.allclose(a, b, atol=1e-5), (a - b).abs().max()
        assert not torch.allclose(a, make_env(cfg, None, seed=5, obs_norm=None).reset()["observation"])
        check_env_specs(fast)
    finally:
        for e in (train, fast, slow):
            e.close()


@pytest.mark.parametrize("env_id,kwargs", [("SphereNav-v0", {"preset": "stage1"}), ("CarSearch-v0", {}),
                                           ("UR3Reach-v0", {})])
def test_torchrls_own_gym_wrapper_builds_every_env(env_id, kwargs):
    """The first call of a TorchRL user: GymEnv passes frameskip and retries without it on Python's
    unexpected-keyword error, which the envs raise for any argument they do not know."""
    from torchrl.envs import GymEnv
    from torchrl.envs.utils import check_env_specs

    import envs  # noqa: F401  (registers the ids)

    env = GymEnv(env_id, **kwargs)
    try:
        check_env_specs(env)
    finally:
        env.close()
