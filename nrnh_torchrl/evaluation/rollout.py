"""Deterministic evaluation episodes on a separately seeded env.

The eval env is reseeded with the same evaluation seed before every evaluation, so successive
evaluations of one run see the same set of episodes (common random numbers), disjoint from training.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

import torch
from torchrl.envs import EnvBase
from torchrl.envs.utils import ExplorationType, set_exploration_type

MAX_EVAL_STEPS = 1_000_000
T = TypeVar("T")


def map_episodes(env: EnvBase, episodes: int, seed: int, play: Callable[[EnvBase], T]) -> list[T]:
    """Seed the env once, then ``play`` it ``episodes`` times deterministically (resets draw on, so episodes differ)."""
    env.set_seed(seed)
    with set_exploration_type(ExplorationType.DETERMINISTIC), torch.no_grad():
        return [play(env) for _ in range(episodes)]

