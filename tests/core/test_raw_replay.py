"""``obs_norm.replay``: raw observations in replay, normalised with the current statistics when sampled."""

from __future__ import annotations

import pytest
import torch
from omegaconf import OmegaConf

from nrnh_torchrl.core.checkpoint import CheckpointManager, expand_replay_state
from nrnh_torchrl.core.envs import RAW_OBS_KEY, make_env, obs_normalizer
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.offpolicy import make_replay, normalizing_sampler, uniform_sampler
from nrnh_torchrl.core.pipeline import run
from tests.conftest import CONF, compose_cfg


def _stage1() -> tuple[dict, dict]:
    env = OmegaConf.to_container(OmegaConf.load(CONF / "env" / "spherenav_stage1.yaml"))
    env["params"]["max_steps"] = 60
    reward = OmegaConf.to_container(OmegaConf.load(CONF / "reward" / "spherenav_curriculum.yaml"))
    return env, reward


def _unit_goal_dir(obs: torch.Tensor) -> torch.Tensor:
    """SphereNav obs = lidar(24), goal_rel(2), velocity(2), goal_dir(2), goal_dist: raw goal_dir has norm 1."""
    return (obs[..., 28:30].norm(dim=-1) - 1.0).abs() < 1e-4


def test_training_env_returns_raw_copy_that_current_stats_normalise():
    env_cfg, reward = _stage1()
    env = make_env(env_cfg, reward, seed=3, obs_norm={"enabled": True, "decay": 0.99, "replay": "raw"})
    try:
        data = env.rollout(40, break_when_any_done=False)
        raw, seen = data["next", RAW_OBS_KEY], data["next", "observation"]
        assert _unit_goal_dir(raw).all() and not _unit_goal_dir(seen).all()
        norm = obs_normalizer(env)
        # the last step was normalised with the statistics as they are now
        expected = (raw[-1] - norm.loc["observation"]) / norm.scale["observation"]
        torch.testing.assert_close(seen[-1], expected, rtol=1e-5, atol=1e-5)
        # earlier steps were normalised with older statistics: the reason replay keeps raw ones
        older = (raw[0] - norm.loc["observation"]) / norm.scale["observation"]
        assert not torch.allclose(seen[0], older, atol=1e-3)
    finally:
        env.close()


def test_normalized_mode_has_no_raw_copy_and_bad_mode_is_named():
    env_cfg, reward = _stage1()
    env = make_env(env_cfg, reward, seed=3, obs_norm={"enabled": True, "replay": "normalized"})
    try:
        assert RAW_OBS_KEY not in env.observation_spec.keys()
    finally:
        env.close()
    with pytest.raises(ConfigError, match="obs_norm.replay='stale'.*raw, normalized"):
        make_env(env_cfg, reward, seed=3, obs_norm={"enabled": True, "replay": "stale"})


def test_sampler_normalises_both_observations_with_current_stats():
    env_cfg, reward = _stage1()
    env = make_env(env_cfg, reward, seed=5, obs_norm={"enabled": True, "decay": 0.99, "replay": "raw"})
    try:
        data = env.rollout(30, break_when_any_done=False)
        flat = data.set("observation", data[RAW_OBS_KEY]).set(("next", "observation"), data["next", RAW_OBS_KEY])
        replay = make_replay({"buffer_size": 100, "batch_size": 16})
        replay.extend(flat.select("observation", ("next", "observation"), "action"))
        torch.manual_seed(0)
        raw_batch = uniform_sampler(replay)()
        torch.manual_seed(0)
        batch = normalizing_sampler(uniform_sampler(replay), env)()
        norm = obs_normalizer(env)
        loc, scale = norm.loc["observation"], norm.scale["observation"]
        for key in ("observation", ("next", "observation")):
            torch.testing.assert_close(batch[key], (raw_batch[key] - loc) / scale)
    finally:
        env.close()


@pytest.mark.parametrize("mode", ["raw", "normalized"])
def test_replay_of_a_run_holds_what_the_mode_says(mode, tiny, tmp_path):
    overrides = ["env=spherenav_stage1", "reward=spherenav_curriculum", "train.save_replay_buffer=true",
                 "train.total_frames=200", f"obs_norm.replay={mode}"]
    cfg = compose_cfg(tiny + overrides)
    run(cfg, run_dir=tmp_path)
    _, state = CheckpointManager(tmp_path).latest_good()
    from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer

    rb = TensorDictReplayBuffer(storage=LazyTensorStorage(5000))
    rb.load_state_dict(expand_replay_state(state["replay"], 5000))
    stored = rb[:]["observation"]
    assert bool(_unit_goal_dir(stored).all()) == (mode == "raw")
