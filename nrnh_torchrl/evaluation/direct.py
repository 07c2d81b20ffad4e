"""Evaluation episodes stepped on the gymnasium env directly, with the same policy module.

A TorchRL rollout of one env spends most of each step in wrapper and TensorDict bookkeeping (several
times the simulator's own step time). Evaluation needs none of it: the
policy sees the observation normalised by the frozen training statistics, and the episode's outcome
comes from ``info``. Same policy, same statistics, same env: only the plumbing is skipped.
"""

from __future__ import annotations

from collections.abc import Sequence

import gymnasium as gym
import numpy as np
import torch
from tensordict import TensorDict
from tensordict.nn import TensorDictModuleBase
from torchrl.envs import ObservationNorm, TransformedEnv
from torchrl.envs.utils import ExplorationType, set_exploration_type

from nrnh_torchrl.core.device import module_device
from nrnh_torchrl.core.envs import OBS_KEY, episode_step_limit, gym_unwrapped, obs_normalizer
from nrnh_torchrl.evaluation.metrics import Episode, outcome_of


class DirectPolicy:
    """obs (NumPy, or a Dict space's dict) -> env action: affine normalisation, the policy, action decoding.

    Discrete policies emit torchrl's one-hot (or categorical) actions; a gymnasium ``Discrete`` env wants the
    index, so ``discrete=True`` decodes it. A policy on a GPU (a GPU learner's, during training) gets the
    observations there and hands its action back to the CPU.
    """

    def __init__(self, policy: TensorDictModuleBase, loc: torch.Tensor | None, scale: torch.Tensor | None,
                 discrete: bool = False) -> None:
        self.device = module_device(policy)
        if loc is not None:
            loc, scale = loc.to(self.device), scale.to(self.device)
        self.policy, self.loc, self.scale, self.discrete = policy, loc, scale, discrete

    @classmethod
    def for_env(cls, policy: TensorDictModuleBase, env: TransformedEnv) -> DirectPolicy:
        """Use ``env``'s frozen ObservationNorm statistics (see ``make_env(frozen_norm=True)``)."""
        discrete = env.action_spec.domain == "discrete"
        norm = obs_normalizer(env)
        if norm is None:
            return cls(policy, None, None, discrete)
        if not isinstance(norm, ObservationNorm):
            norm = norm.to_observation_norm()
        return cls(policy, norm.loc.detach().clone(), norm.scale.detach().clone(), discrete)

    def _act(self, x: torch.Tensor) -> torch.Tensor:
        x = x.to(self.device)
        if self.loc is not None:
            x = (x - self.loc) / self.scale
        return self.policy(TensorDict({OBS_KEY: x}, batch_size=x.shape[:-1]))["action"].cpu()

    def __call__(self, obs: np.ndarray | dict) -> np.ndarray | int:
        if isinstance(obs, dict):
            obs = obs[OBS_KEY]
        action = self._act(torch.as_tensor(obs, dtype=torch.float32))
        if self.discrete:
            return int(action.argmax()) if action.ndim and action.shape[-1] > 1 else int(action)
        return action.numpy()

    def batch(self, observations: Sequence[np.ndarray | dict]) -> list[np.ndarray | int]:
        """One policy call for several envs' observations; one env action per observation."""
        rows = [o[OBS_KEY] if isinstance(o, dict) else o for o in observations]
        action = self._act(torch.as_tensor(np.stack(rows), dtype=torch.float32))
        if self.discrete:
            idx = action.argmax(-1) if action.ndim > 1 and action.shape[-1] > 1 else action.reshape(-1)
            return [int(i) for i in idx]
        return list(action.numpy())


def run_direct_episodes(
    env: gym.Env,
    policy: DirectPolicy,
    episodes: int,
    seed: int,
    term_names: Sequence[str] = (),
    max_steps: int | None = None,
) -> list[Episode]:
    """``episodes`` deterministic episodes; the first reset takes ``seed``, later ones continue its stream; each
    episode ends at ``max_steps`` (default: the env's time limit) if it has not ended before."""
    max_steps = episode_step_limit(env) if max_steps is None else max_steps
    out = []
    with set_exploration_type(ExplorationType.DETERMINISTIC), torch.no_grad():
        obs, info = env.reset(seed=seed)
        for i in range(episodes):
            if i:
                obs, info = env.reset()
            ret, length, done = 0.0, 0, False
            while not done:
                obs, reward, terminated, truncated, info = env.step(policy(obs))
                ret += float(reward)
                length += 1
                done = terminated or truncated or length >= max_steps
            terms = None
            if term_names and "episode_reward_terms" in info:
                terms = dict(zip(term_names, np.asarray(info["episode_reward_terms"]).tolist(), strict=True))
            outcome = outcome_of(bool(info.get("success", False)), bool(info.get("collision", False)))
            out.append(Episode(ret=ret, length=length, outcome=outcome, terms=terms))
    return out


def evaluate_direct(
    eval_env: TransformedEnv, policy: TensorDictModuleBase, episodes: int, seed: int, term_names: Sequence[str] = ()
) -> list[Episode]:
    """Run the episodes on the gymnasium env inside a TorchRL env made by ``make_env``."""
    return run_direct_episodes(gym_unwrapped(eval_env), DirectPolicy.for_env(policy, eval_env), episodes, seed,
                               term_names, episode_step_limit(eval_env))
