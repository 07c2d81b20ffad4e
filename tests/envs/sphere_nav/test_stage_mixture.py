"""The stage-mixture env: members drawn by weight, one seed fixing the whole stream, clear errors."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import envs  # noqa: F401  (registers the ids)

STAGE1, STAGE4 = {"preset": "stage1", "max_steps": 40}, {"preset": "stage4", "max_steps": 40}


def mixture(weights, members=(STAGE1, STAGE4)):
    return gym.make("SphereNavMixture-v0", members=list(members), weights=weights).unwrapped


def members_drawn(env, seed, n):
    env.reset(seed=seed)
    out = [env.active]
    for _ in range(n - 1):
        out.append(env.reset()[1]["member"])
    return out


def test_members_follow_the_weights_and_the_seed():
    env = mixture([0.75, 0.25])
    drawn = members_drawn(env, 3, 400)
    assert set(drawn) == {0, 1}
    # binomial(400, 0.25): mean 100, sd 8.7
    assert 60 < drawn.count(1) < 140
    assert members_drawn(env, 3, 50) == drawn[:50]
    assert members_drawn(env, 4, 50) != drawn[:50]
    env.close()


def test_an_episode_is_the_members_episode():
    env = mixture([0.5, 0.5])
    obs_a, _ = env.reset(seed=11)
    member = env.active
    steps_a = [env.step(np.array([0.3, -0.2]))[0] for _ in range(5)]
    obs_b, info = env.reset(seed=11)
    steps_b = [env.step(np.array([0.3, -0.2]))[0] for _ in range(5)]
    assert info["member"] == member
    np.testing.assert_array_equal(obs_a, obs_b)
    np.testing.assert_array_equal(np.stack(steps_a), np.stack(steps_b))
    # the stage-4 arena (40 m) is 4x the stage-1 one: its goals lie farther than any stage-1 goal can
    dist = [env.reset()[1]["goal_distance"] for _ in range(30)]
    env.close()
    assert max(dist) > 10.0 * 0.8 * np.sqrt(2)


def test_passes_gymnasium_check_env():
    env = mixture([0.5, 0.5])
    check_env(env, skip_render_check=True)
    env.close()


def test_observation_bounds_cover_every_member():
    env = mixture([0.5, 0.5])
    for member in env.members:
        assert np.all(env.observation_space.low <= member.observation_space.low)
        assert np.all(env.observation_space.high >= member.observation_space.high)
    env.close()


@pytest.mark.parametrize(
    "members, weights, match",
    [
        ((STAGE1, {**STAGE4, "lidar_rays": 16}), [0.5, 0.5], "same observation layout"),
        ((STAGE1, STAGE4), [0.5], "equal length"),
        ((STAGE1, STAGE4), [0.0, 0.0], "not all 0"),
        ((STAGE1, STAGE4), [1.0, float("nan")], "weights"),
    ],
)
def test_bad_mixtures_raise(members, weights, match):
    with pytest.raises(ValueError, match=match):
        mixture(weights, members)
