"""``reward.ablate``: the named terms get weight 0, so one sweep removes each term in turn."""

from __future__ import annotations

import pytest

from nrnh_torchrl.core.envs import gym_kwargs, make_gym_env
from nrnh_torchrl.core.errors import ConfigError
from tests.conftest import compose_cfg


def _kwargs(*overrides: str) -> dict:
    cfg = compose_cfg(["env=spherenav_stage1", *overrides])
    return gym_kwargs(cfg["env"], cfg["reward"])


def test_ablate_one_or_several_terms():
    full = _kwargs()["reward"]
    assert full["safety"]["weight"] == 8.0 and full["progress"]["weight"] == 12.0
    one = _kwargs("reward.ablate=safety")["reward"]
    assert one["safety"] == {**full["safety"], "weight": 0.0}
    assert {k: v for k, v in one.items() if k != "safety"} == {k: v for k, v in full.items() if k != "safety"}
    both = _kwargs("reward.ablate=[safety,progress]")["reward"]
    assert both["safety"]["weight"] == 0.0 and both["progress"]["weight"] == 0.0
    assert both["time"] == full["time"]


def test_ablated_term_contributes_nothing_to_the_reward():
    for ablate, expect_safety_zero in (("null", False), ("safety", True)):
        cfg = compose_cfg(["env=spherenav_stage1", f"reward.ablate={ablate}"])
        env = make_gym_env(cfg["env"], cfg["reward"])
        try:
            env.reset(seed=0)
            safety = 0.0
            for _ in range(200):
                _, _, term, trunc, info = env.step(env.action_space.sample() * 0 + [-1.0, -1.0])  # into the corner
                if term or trunc:
                    break
            safety = dict(zip(env.unwrapped.reward_term_names, info["episode_reward_terms"], strict=True))["safety"]
            assert (safety == 0.0) == expect_safety_zero, (ablate, safety)
        finally:
            env.close()


def test_unknown_term_is_named_with_the_allowed_ones():
    with pytest.raises(ConfigError, match="reward.ablate names 'saftey'.*its terms: progress, time"):
        _kwargs("reward.ablate=saftey")
