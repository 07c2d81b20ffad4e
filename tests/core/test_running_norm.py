"""LeanVecNorm: VecNormV2's statistics and outputs, bit for bit, without its NaN from a negative variance."""

from __future__ import annotations

import pytest
import torch
from omegaconf import OmegaConf
from torchrl.envs import TransformedEnv
from torchrl.envs.transforms import VecNormV2

from nrnh_torchrl.core.envs import OBS_KEY, make_env, obs_normalizer
from nrnh_torchrl.core.running_norm import LeanVecNorm, loc_scale
from tests.conftest import CONF


def _stage1_env(seed: int, decay: float, lean: bool = True) -> TransformedEnv:
    env = OmegaConf.to_container(OmegaConf.load(CONF / "env" / "spherenav_stage1.yaml"))
    env["params"]["max_steps"] = 50  # several resets inside the rollout
    reward = OmegaConf.to_container(OmegaConf.load(CONF / "reward" / "spherenav_curriculum.yaml"))
    return make_env(env, reward, seed, {"enabled": True, "decay": decay, "replay": "raw"}, lean_norm=lean)


@pytest.mark.parametrize("decay", [0.99, 0.9999, 1.0])
def test_lean_norm_matches_vecnormv2_bit_for_bit(decay):
    lean_env, stock_env = _stage1_env(4, decay), _stage1_env(4, decay, lean=False)
    assert type(obs_normalizer(lean_env)) is LeanVecNorm and type(obs_normalizer(stock_env)) is VecNormV2
    try:
        torch.manual_seed(0)
        actions = torch.rand(160, 2) * 2 - 1
        out, resets = [], 0
        for env in (lean_env, stock_env):
            td = env.reset()
            seen = []
            for a in actions:
                td["action"] = a
                step, td = env.step_and_maybe_reset(td)
                seen.append(step["next", OBS_KEY].clone())
                resets += int(step["next", "done"])
            out.append(torch.stack(seen))
        ours, theirs = out
        assert torch.isfinite(ours).all()
        finite = torch.isfinite(theirs)
        assert torch.equal(ours[finite], theirs[finite])
        # decay 1: VecNormV2 takes the root of a rounding-negative variance on the first steps and returns NaN
        assert finite.all() == (decay != 1.0)
        lean, stock = obs_normalizer(lean_env), obs_normalizer(stock_env)
        for stat in ("_loc", "_var", "_count"):
            assert torch.equal(getattr(lean, stat).get(OBS_KEY), getattr(stock, stat).get(OBS_KEY)), stat
        assert resets >= 4  # both runs crossed episode ends: resets update the statistics too
        assert int(lean._count.get(OBS_KEY)) == 1 + 160 + resets // 2
        for plain, stock_td in zip(loc_scale(lean, OBS_KEY), lean._get_loc_scale(), strict=True):
            assert torch.equal(plain, stock_td[OBS_KEY])
    finally:
        lean_env.close()
        stock_env.close()


def test_frozen_lean_norm_normalises_without_updating():
    env = _stage1_env(2, 0.99)
    try:
        env.rollout(20, break_when_any_done=False)
        norm = obs_normalizer(env).freeze()
        before = {stat: getattr(norm, stat).get(OBS_KEY).clone() for stat in ("_loc", "_var", "_count")}
        data = env.rollout(10, break_when_any_done=False)
        for stat, value in before.items():
            assert torch.equal(getattr(norm, stat).get(OBS_KEY), value), stat
        loc, scale = loc_scale(norm, OBS_KEY)
        torch.testing.assert_close(data["next", OBS_KEY], (data["next", "raw_observation"] - loc) / scale)
    finally:
        env.close()
