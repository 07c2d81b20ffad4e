"""A SphereNav env that draws each episode's scene from one of several configurations (e.g. curriculum stages).

Used for rehearsal in the curriculum: a later stage trains partly on earlier stages' scenes, so that the agent
does not forget them (see ``curriculum.rehearsal``). One generator, the mixture's ``np_random``, draws both the
member of each episode and the seed that member's episode starts from, so a seed fixes the whole stream and a
checkpoint of that one generator resumes it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import gymnasium as gym
import numpy as np

from envs.sphere_nav.env import SphereNavEnv

SEED_BOUND = 2**63 - 1


class StageMixtureEnv(gym.Env):
    """Episodes of ``members[i]`` (SphereNav keyword arguments) with probability ``weights[i]``.

    All members must give observations of one shape and act in one action space; the observation bounds are
    the union of theirs. ``info["member"]`` says which member the episode came from.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 40}

    def __init__(
        self,
        *,
        members: Sequence[Mapping[str, Any]],
        weights: Sequence[float],
        reward: Mapping[str, Any] | None = None,
        render_mode: str | None = None,
    ) -> None:
        if len(members) == 0 or len(members) != len(weights):
            raise ValueError(f"members ({len(members)}) and weights ({len(weights)}) must be non-empty and "
                             "of equal length")
        w = np.asarray(weights, dtype=np.float64)
        if not (np.all(np.isfinite(w)) and np.all(w >= 0.0) and w.sum() > 0.0):
            raise ValueError(f"weights={list(weights)!r} are invalid; allowed: finite numbers >= 0, not all 0")
        self.weights = w / w.sum()
        extra = {} if reward is None else {"reward": reward}
        self.members = [SphereNavEnv(**dict(m), **extra, render_mode=render_mode) for m in members]
        first = self.members[0]
        for i, env in enumerate(self.members[1:], start=1):
            if env.observation_space.shape != first.observation_space.shape:
                raise ValueError(f"member {i} observes shape {env.observation_space.shape}, member 0 "
                                 f"{first.observation_space.shape}; all members need the same observation layout")
            if env.action_space != first.action_space:
                raise ValueError(f"member {i} acts in {env.action_space}, member 0 in {first.action_space}")
        low = np.min([e.observation_space.low for e in self.members], axis=0)
        high = np.max([e.observation_space.high for e in self.members], axis=0)
        self.observation_space = gym.spaces.Box(low, high, dtype=first.observation_space.dtype)
        self.action_space = first.action_space
        self.render_mode = render_mode
        self.active = 0

    @property
    def reward_term_names(self) -> tuple[str, ...]:
        return self.members[0].reward_term_names

    @property
    def config(self) -> Any:
        """The active member's config (its observation features are every member's)."""
        return self.members[self.active].config

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        self.active = int(self.np_random.choice(len(self.members), p=self.weights))
        member_seed = int(self.np_random.integers(SEED_BOUND))
        obs, info = self.members[self.active].reset(seed=member_seed, options=options)
        info["member"] = self.active
        return obs, info

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        obs, reward, terminated, truncated, info = self.members[self.active].step(action)
        info["member"] = self.active
        return obs, reward, terminated, truncated, info

    def render(self) -> np.ndarray | None:
        return self.members[self.active].render()

    def close(self) -> None:
        for env in self.members:
            env.close()
