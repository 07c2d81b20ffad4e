"""Batched evaluation: K envs in lockstep give exactly the episodes one env gives, in seed order."""

import gymnasium as gym
import pytest
import torch
from tensordict.nn import TensorDictModule
from torch import nn

import envs  # noqa: F401
from nrnh_torchrl.evaluation.batched import episode_seeds, play_batched
from nrnh_torchrl.evaluation.direct import DirectPolicy


def _policy() -> DirectPolicy:
    torch.manual_seed(0)
    net = nn.Sequential(nn.Linear(31, 2), nn.Tanh())
    return DirectPolicy(TensorDictModule(net, in_keys=["observation"], out_keys=["action"]), None, None)


def _envs(k: int) -> list[gym.Env]:
    return [gym.make("SphereNav-v0", stage=1, max_steps=25).unwrapped for _ in range(k)]


def test_results_do_not_depend_on_the_number_of_envs():
    seeds = episode_seeds(7, 5)
    assert len(set(seeds)) == 5 and seeds == episode_seeds(7, 5) and seeds != episode_seeds(8, 5)
    one, three = _envs(1), _envs(3)
    try:
        alone = play_batched(one, _policy(), seeds)
        together = play_batched(three, _policy(), seeds)
    finally:
        for e in one + three:
            e.close()
    assert len(alone) == len(together) == 5
    for (ea, ta), (eb, tb) in zip(alone, together, strict=True):
        # a batched matrix product may round the last bit differently from a single row's
        assert (ea.length, ea.outcome) == (eb.length, eb.outcome) and ea.ret == pytest.approx(eb.ret, abs=1e-4)
        assert ta.positions == pytest.approx(tb.positions, abs=1e-5)
    starts = {tuple(t.positions[0].round(4)) for _, t in alone}
    assert len(starts) == 5  # every episode starts elsewhere


def test_batch_call_matches_single_calls():
    act = _policy()
    obs = [torch.randn(31).numpy() for _ in range(4)]
    with torch.no_grad():
        batched = act.batch(obs)
        for o, a in zip(obs, batched, strict=True):
            assert a == pytest.approx(act(o), abs=1e-6)
