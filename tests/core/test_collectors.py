"""train.collector: torchrl's process collectors get the learner's weights and share the observation statistics."""

from __future__ import annotations

from functools import partial

import pytest
import torch
from omegaconf import OmegaConf

from nrnh_torchrl.core.collectors import collector_mode, collector_workers, make_collector
from nrnh_torchrl.core.config_check import check_config
from nrnh_torchrl.core.envs import make_env, obs_normalizer
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.models.actor_critic import deterministic_actor, materialize
from tests.conftest import CONF, compose_cfg


def _stage1(max_steps: int) -> tuple:
    """(env factory, a training env from it, a small deterministic actor for it)."""
    env_cfg = OmegaConf.to_container(OmegaConf.load(CONF / "env" / "spherenav_stage1.yaml"))
    env_cfg["params"]["max_steps"] = max_steps
    factory = partial(make_env, env_cfg, None, 0, {"enabled": True, "decay": 0.99})
    env = factory()
    actor = deterministic_actor(env.action_spec, [8])
    materialize(env.fake_tensordict(), actor)
    return factory, env, actor


@pytest.mark.timeout(180)
@pytest.mark.parametrize("mode", ["async", "multi_sync"])
def test_weights_reach_the_workers_and_statistics_are_shared(mode):
    factory, env, actor = _stage1(max_steps=40)
    norm = obs_normalizer(env)
    collector = make_collector(mode, train_env=env, env_factory=factory, policy=actor, frames_per_batch=20,
                               total_frames=240, init_random_frames=0, workers=2, seed=3)
    try:
        actions, counts = [], []
        for i, batch in enumerate(collector):
            actions.append(batch["action"].reshape(-1, 2))
            counts.append(int(norm._count["observation"]))
            if i == 0:  # the "learner" step: the policy now always pushes +x, +y at full force
                with torch.no_grad():
                    for p in actor.parameters():
                        p.zero_()
                    actor.module[0].module[-1].bias.fill_(10.0)
            collector.update_policy_weights_()
        assert len(actions) == 12
        assert not torch.allclose(actions[0], torch.ones_like(actions[0]))
        assert all(torch.allclose(a, torch.ones_like(a)) for a in actions[3:])  # at most 2 batches stale
        # the training env never stepped, yet its statistics count every frame the workers collected (and no
        # more than the batches they may have begun beyond the last; EnvCreator's shadow step is not counted)
        assert counts[0] >= 20 and counts == sorted(counts) and 240 <= counts[-1] <= 240 + 2 * 2 * 20
    finally:
        collector.shutdown()
        env.close()


@pytest.mark.timeout(120)
def test_workers_draw_different_episodes():
    """multi_sync's workers are seeded apart: their first steps differ (a copy of one stream would not)."""
    factory, env, actor = _stage1(max_steps=40)
    collector = make_collector("multi_sync", train_env=env, env_factory=factory, policy=actor, frames_per_batch=20,
                               total_frames=20, init_random_frames=0, workers=2, seed=5)
    try:
        batch = next(iter(collector))
        assert batch.batch_size[0] == 2
        assert not torch.allclose(batch["observation"][0, 0], batch["observation"][1, 0])
    finally:
        collector.shutdown()
        env.close()


def test_collector_names_and_the_older_spelling():
    assert collector_mode({}) == "sync"
    assert collector_mode({"collector": "multi_async"}) == "multi_async"
    assert collector_mode({"async_collection": True}) == "async"
    assert collector_mode({"collector": "async", "async_collection": True}) == "async"
    with pytest.raises(ConfigError, match=r"train.collector='ray' is not known; allowed: sync, async, multi_sync"):
        collector_mode({"collector": "ray"})
    with pytest.raises(ConfigError, match="contradicts train.collector='multi_sync'"):
        collector_mode({"collector": "multi_sync", "async_collection": True})
    assert collector_workers({"collector_workers": 4, "frames_per_batch": 50}, "async") == 1
    assert collector_workers({"collector_workers": 5, "frames_per_batch": 50}, "multi_async") == 5
    with pytest.raises(ConfigError, match="not a multiple of train.collector_workers=3"):
        collector_workers({"collector_workers": 3, "frames_per_batch": 50}, "multi_sync")
    with pytest.raises(ConfigError, match=r"train.collector_workers=0 is invalid"):
        collector_workers({"collector_workers": 0, "frames_per_batch": 50}, "multi_sync")


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (["train.collector=gpu"], "train.collector='gpu' is not known"),
        (["train.collector=async", "train.exact_resume=true", "train.save_replay_buffer=true"],
         "train.collector=async cannot be combined with train.exact_resume=true"),
        (["train.collector=multi_async", "algo.n_step=3"],
         "train.collector=multi_async cannot be combined with algo.n_step=3"),
        (["train.collector=multi_sync", "train.num_envs=2"],
         "train.num_envs=2 cannot be combined with train.collector"),
    ],
)
def test_bad_collector_settings_are_refused(overrides, message):
    plain = OmegaConf.to_container(compose_cfg(["env=spherenav_stage1", "algo=sac", *overrides]), resolve=True)
    with pytest.raises(ConfigError, match=message):
        check_config(plain)


@pytest.mark.parametrize("overrides", [["pipeline=curriculum"], ["env=car_static_a", "algo=nrnh"],
                                       ["env=ur3_reach", "reward=ur3", "algo=q_learning"]])
def test_a_process_collector_is_refused_where_a_job_collects_in_its_own_loop(overrides):
    """The curriculum, the tri-fold pipeline and the tabular learners would silently ignore train.collector."""
    plain = OmegaConf.to_container(compose_cfg([*overrides, "train.collector=async"]), resolve=True)
    with pytest.raises(ConfigError, match="train.collector=async applies to single off-policy training runs"):
        check_config(plain)
