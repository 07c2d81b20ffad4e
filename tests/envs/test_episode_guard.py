"""Every env refuses a step outside a live episode and any use after close(), in one clear error."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.error import ClosedEnvironmentError, ResetNeeded

import envs  # noqa: F401  (registers the ids)

ENVS = {
    "SphereNav-v0": ({"max_steps": 3}, np.zeros(2, dtype=np.float32)),
    "CarSearch-v0": ({"max_steps": 2}, 0),
    "UR3Reach-v0": ({"max_steps": 2}, 0),
}


@pytest.mark.parametrize("env_id", sorted(ENVS))
def test_a_step_needs_a_live_episode_and_a_closed_env_says_so(env_id):
    kwargs, action = ENVS[env_id]
    env = gym.make(env_id, disable_env_checker=True, **kwargs).unwrapped  # the bare env, without gymnasium's checks
    try:
        with pytest.raises(ResetNeeded, match="call reset"):
            env.step(action)
        env.reset(seed=0)
        done = False
        for _ in range(10):
            _, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                done = True
                break
        assert done
        with pytest.raises(ResetNeeded, match=f"{type(env).__name__}.step.. needs a live episode"):
            env.step(action)
        env.reset(seed=1)
        env.step(action)  # a new episode steps again
    finally:
        env.close()
    with pytest.raises(ClosedEnvironmentError, match="is closed"):
        env.step(action)
    with pytest.raises(ClosedEnvironmentError, match="is closed"):
        env.reset(seed=2)
    env.close()  # closing twice is harmless
