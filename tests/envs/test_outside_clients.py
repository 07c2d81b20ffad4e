"""Clients outside the project use the gymnasium envs as they are: Stable-Baselines3's checker passes on all three,
and a short SB3 training run goes through SphereNav (with and without perturbations)."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest

import envs  # noqa: F401  (registers the ids)

sb3 = pytest.importorskip("stable_baselines3", reason="stable-baselines3 is in the dev extra")


@pytest.mark.parametrize(("env_id", "kwargs"), [
    ("SphereNav-v0", {"preset": "stage1"}),
    ("SphereNav-v0", {"preset": "stage2", "perturb": {"lidar_noise_m": 0.05, "action_delay_steps": 1}}),
    ("CarSearch-v0", {}),
    ("UR3Reach-v0", {}),
])
def test_sb3_check_env_passes_without_warnings(env_id, kwargs):
    from stable_baselines3.common.env_checker import check_env

    env = gym.make(env_id, **kwargs).unwrapped
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            check_env(env, warn=True)
        assert [str(w.message) for w in caught if "stable_baselines3" in w.filename] == []
    finally:
        env.close()


def test_a_short_sb3_sac_run_trains_on_spherenav():
    env = gym.make("SphereNav-v0", preset="stage1", max_steps=50)
    try:
        model = sb3.SAC("MlpPolicy", env, learning_starts=50, batch_size=32, policy_kwargs={"net_arch": [32, 32]},
                        seed=0, verbose=0)
        before = [p.detach().clone() for p in model.actor.parameters()]
        model.learn(150)
        assert model.num_timesteps == 150
        assert any(not np.allclose(a.numpy(), b.detach().numpy()) for a, b in zip(before, model.actor.parameters()))
        action, _ = model.predict(env.reset(seed=1)[0], deterministic=True)
        assert env.action_space.contains(action.astype(np.float32))
    finally:
        env.close()
