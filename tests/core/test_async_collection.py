"""The collection process: the learner's weights reach it, and its batches arrive whole and in order."""

from __future__ import annotations

import math
import time
from functools import partial

import torch
from omegaconf import OmegaConf

from nrnh_torchrl.core.async_collection import async_batches
from nrnh_torchrl.core.envs import make_env, obs_normalizer
from nrnh_torchrl.models.actor_critic import deterministic_actor, materialize
from tests.conftest import CONF


def _stage1(max_steps: int) -> tuple:
    """(env factory, a training env from it, a small deterministic actor for it)."""
    env_cfg = OmegaConf.to_container(OmegaConf.load(CONF / "env" / "spherenav_stage1.yaml"))
    env_cfg["params"]["max_steps"] = max_steps
    factory = partial(make_env, env_cfg, None, 0, {"enabled": True, "decay": 0.99})
    env = factory()
    actor = deterministic_actor(env.action_spec, [8])
    materialize(env.fake_tensordict(), actor)
    return factory, env, actor


def test_weights_reach_the_worker():
    factory, env, actor = _stage1(max_steps=40)
    norm = obs_normalizer(env)
    before = norm.to_observation_norm().loc.clone()
    batches = async_batches(factory, env, actor, remaining=200, frames_per_batch=20, init_random_frames=0)
    try:
        actions = []
        for i, batch in enumerate(batches):
            actions.append(batch["action"])
            if i == 0:  # the "learner" step: the policy now always pushes +x, +y at full force
                with torch.no_grad():
                    for p in actor.parameters():
                        p.zero_()
                    actor.module[0].module[-1].bias.fill_(10.0)
        assert len(actions) == 10
        assert not torch.allclose(actions[0], torch.ones_like(actions[0]))
        assert all(torch.allclose(a, torch.ones_like(a)) for a in actions[2:])  # at most 1 batch stale
        # the training env adopted the worker's running statistics (it never stepped itself)
        assert not torch.equal(before, norm.to_observation_norm().loc)
    finally:
        batches.close()
        env.close()


def test_with_a_slow_learner_the_worker_collects_at_most_one_batch_behind():
    """The learner takes longer per batch than collection (as in training): the worker must not collect ahead
    with old weights. Each batch's actions show which weights collected it (the bias is the batch index)."""
    factory, env, actor = _stage1(max_steps=40)
    last = actor.module[0].module[-1]
    batches = async_batches(factory, env, actor, remaining=160, frames_per_batch=10, init_random_frames=0)
    try:
        seen = []
        for i, batch in enumerate(batches):
            seen.append(batch["action"])
            time.sleep(0.3)  # a slow learner: the worker collects 10 frames in a few ms
            with torch.no_grad():  # what this "update" produced: actions tanh(0.1 * (i + 1)) everywhere
                for p in actor.parameters():
                    p.zero_()
                last.bias.fill_(0.1 * (i + 1))
        assert len(seen) == 16
        for k in range(2, 16):  # batch k was collected with the weights published after batch k - 2, no older
            expected = torch.full_like(seen[k], math.tanh(0.1 * (k - 1)))
            assert torch.allclose(seen[k], expected, atol=1e-5), (k, seen[k][0])
    finally:
        batches.close()
        env.close()


def test_batches_arrive_whole_and_in_order():
    """Shared-memory slots are reused: no batch may change after it was yielded, none may be lost or repeated."""
    factory, env, actor = _stage1(max_steps=25)
    batches = async_batches(factory, env, actor, remaining=200, frames_per_batch=20, init_random_frames=0)
    try:
        kept, copies = [], []
        for batch in batches:
            kept.append(batch)
            copies.append(batch.clone())
        assert len(kept) == 10
        for batch, copy_ in zip(kept, copies, strict=True):
            assert (batch == copy_).all()  # a slot reused later did not write through to a yielded batch
        steps = torch.cat([b["next", "step_count"].reshape(-1) for b in kept])
        # one frame after another: the step counter rises by one within an episode and restarts at a reset
        assert all(int(b) == int(a) + 1 or int(b) == 1 for a, b in zip(steps[:-1], steps[1:], strict=True))
        assert int((steps == 1).sum()) == 8  # 200 frames of 25-step episodes
    finally:
        batches.close()
        env.close()
