"""Evaluation episodes end at the env's time limit, also on a bare simulator that never terminates by itself."""

import gymnasium as gym
import pytest

from nrnh_torchrl.core.envs import episode_step_limit
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.pipeline import run
from tests.conftest import TINY, compose_cfg


@pytest.mark.timeout(300)
def test_a_pendulum_run_ends_its_evaluations(tmp_path):
    """Pendulum never terminates: only gymnasium's 200-step TimeLimit ends an episode, and evaluation keeps it."""
    overrides = [o for o in TINY if not o.startswith("env.params.max_steps")] + ["env=gym_pendulum", "logger=none",
                                                                                  "reward=none"]
    summary = run(compose_cfg(overrides), run_dir=tmp_path / "run")
    assert summary["eval"]["n"] == 2 and summary["eval"]["mean_length"] == 200


def test_the_limit_comes_from_the_time_limit_or_the_env():
    import envs  # noqa: F401

    assert episode_step_limit(gym.make("Pendulum-v1")) == 200
    sphere = gym.make("SphereNav-v0", disable_env_checker=True, max_steps=77)
    try:
        assert episode_step_limit(sphere) == 77
    finally:
        sphere.close()


def test_an_env_without_any_limit_is_refused():
    class Endless(gym.Env):
        observation_space = gym.spaces.Box(-1, 1, (1,))
        action_space = gym.spaces.Box(-1, 1, (1,))

    with pytest.raises(ConfigError, match="'Endless' has no time limit"):
        episode_step_limit(Endless())
