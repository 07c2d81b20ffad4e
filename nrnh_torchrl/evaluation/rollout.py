"""Deterministic evaluation episodes on a separately seeded env.

The eval env is reseeded with the same evaluation seed before every evaluation, so successive
evaluations of one run see the same set of episodes (common random numbers), disjoint from training.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TypeVar

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModuleBase
from torchrl.envs import EnvBase
from torchrl.envs.utils import ExplorationType, set_exploration_type

from nrnh_torchrl.evaluation.metrics import Episode, outcome_of

MAX_EVAL_STEPS = 1_000_000
T = TypeVar("T")


def episode_from_rollout(td: TensorDictBase, term_names: Sequence[str] = ()) -> Episode:
    """Read return, length, outcome and per-term sums from one finished episode's rollout."""
    last = td[-1]["next"]
    success = bool(last.get("success", torch.tensor(False)))
    collision = bool(last.get("collision", torch.tensor(False)))
    terms = None
    if term_names and "episode_reward_terms" in last.keys():
        vals = last["episode_reward_terms"].tolist()
        terms = dict(zip(term_names, vals, strict=True))
    return Episode(
        ret=float(td["next", "reward"].sum()),
        length=int(td.shape[0]),
        outcome=outcome_of(success, collision),
        terms=terms,
    )


def map_episodes(env: EnvBase, episodes: int, seed: int, play: Callable[[EnvBase], T]) -> list[T]:
    """Seed the env once, then ``play`` it ``episodes`` times deterministically (resets draw on, so episodes differ)."""
    env.set_seed(seed)
    with set_exploration_type(ExplorationType.DETERMINISTIC), torch.no_grad():
        return [play(env) for _ in range(episodes)]


def run_episodes(
    env: EnvBase,
    policy: TensorDictModuleBase,
    episodes: int,
    seed: int,
    term_names: Sequence[str] = (),
) -> list[Episode]:
    """Run ``episodes`` deterministic episodes from a fresh seed; the env auto-resets between them."""

    def play(e: EnvBase) -> Episode:
        td = e.rollout(MAX_EVAL_STEPS, policy=policy, break_when_any_done=True, auto_cast_to_device=False)
        return episode_from_rollout(td, term_names)

    return map_episodes(env, episodes, seed, play)
