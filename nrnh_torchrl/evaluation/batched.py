"""Many evaluation episodes at once: K gymnasium envs stepped in lockstep, one batched policy call per step.

Why: at evaluation a policy call (TensorDict plumbing plus the MLP) costs about as much as a SphereNav step;
with K envs it is paid once per K steps. Episode i of a configuration is reset with its own seed, drawn from
the configuration's seed by ``numpy.random.SeedSequence``, so which episodes run does not depend on K, on the
number of worker processes, or on which env slot plays an episode; results agree up to the last-bit rounding
of a batched matrix product (measured: ~1e-7 m in positions over 25 steps).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager

import gymnasium as gym
import numpy as np
import torch
from torchrl.envs.utils import ExplorationType, set_exploration_type

from nrnh_torchrl.core.envs import make_gym_env
from nrnh_torchrl.evaluation.direct import DirectPolicy
from nrnh_torchrl.evaluation.metrics import Episode
from nrnh_torchrl.evaluation.rollout import MAX_EVAL_STEPS
from nrnh_torchrl.evaluation.trajectories import EpisodeRecorder, Trajectory


def episode_seeds(seed: int, episodes: int) -> list[int]:
    """The reset seed of each of a configuration's ``episodes`` episodes."""
    return [int(s) for s in np.random.SeedSequence(int(seed)).generate_state(episodes)]


@contextmanager
def spare_envs(env_cfg: Mapping, reward_cfg: Mapping | None, envs_per_worker: int,
               episodes: int) -> Iterator[list[gym.Env]]:
    """The bare simulators of ``env_cfg`` stepped beside a worker's own env: ``envs_per_worker`` − 1, fewer when
    there are fewer ``episodes`` (the policy and its statistics come from the first env)."""
    envs = [make_gym_env(env_cfg, reward_cfg) for _ in range(max(0, min(envs_per_worker, episodes) - 1))]
    try:
        yield [e.unwrapped for e in envs]
    finally:
        for e in envs:
            e.close()


def play_batched(envs: Sequence[gym.Env], act: DirectPolicy, seeds: Sequence[int],
                 term_names: Sequence[str] = (), max_steps: int = MAX_EVAL_STEPS) -> list[tuple[Episode, Trajectory]]:
    """One deterministic episode per seed, spread over ``envs``, each cut at ``max_steps`` (the env's time limit,
    :func:`~nrnh_torchrl.core.envs.episode_step_limit`, when the envs are bare simulators); results in seed order."""
    results: list[tuple[Episode, Trajectory] | None] = [None] * len(seeds)
    pending = iter(range(len(seeds)))
    def start(g: gym.Env) -> list | None:
        i = next(pending, None)
        if i is None:
            return None
        obs, info = g.reset(seed=seeds[i])
        return [g, i, EpisodeRecorder(g, info), obs]

    # a slot is [env, episode index, recorder, latest observation]
    slots = [s for s in (start(g) for g in envs) if s is not None]
    with set_exploration_type(ExplorationType.DETERMINISTIC), torch.no_grad():
        while slots:
            actions = act.batch([s[3] for s in slots])
            kept = []
            for slot, action in zip(slots, actions, strict=True):
                g, i, rec, _ = slot
                obs, reward, terminated, truncated, info = g.step(action)
                rec.step(reward, info)
                if terminated or truncated or rec.length >= max_steps:
                    results[i] = rec.finish(info, term_names)
                    slot = start(g)
                else:
                    slot[3] = obs
                if slot is not None:
                    kept.append(slot)
            slots = kept
    return [r for r in results if r is not None]
