"""The collection process receives the learner's weights: a changed policy shows in later batches."""

from __future__ import annotations

from functools import partial

import torch
from omegaconf import OmegaConf

from nrnh_torchrl.async_collection import async_batches
from nrnh_torchrl.envs import make_env, obs_normalizer
from nrnh_torchrl.models.actor_critic import deterministic_actor, materialize
from tests.conftest import CONF


def test_weights_reach_the_worker():
    env_cfg = OmegaConf.to_container(OmegaConf.load(CONF / "env" / "spherenav_stage1.yaml"))
    env_cfg["params"]["max_steps"] = 40
    factory = partial(make_env, env_cfg, None, 0, {"enabled": True, "decay": 0.99})
    env = factory()
    actor = deterministic_actor(env.action_spec, [8])
    materialize(env.fake_tensordict(), actor)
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
        assert all(torch.allclose(a, torch.ones_like(a)) for a in actions[3:])  # at most 2 batches stale
        # the training env adopted the worker's running statistics (it never stepped itself)
        assert not torch.equal(before, norm.to_observation_norm().loc)
    finally:
        batches.close()
        env.close()
