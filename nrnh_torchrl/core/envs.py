"""Turn an env config into a TorchRL env: ``GymWrapper`` + the standard transform stack.

The gymnasium env is built by id from ``env.params`` (plus the reward terms for our own envs), so any
registered gymnasium env works. The transforms count steps, track episode starts for exploration
modules, sum rewards, and normalise observations with running statistics saved in checkpoints.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import partial
from typing import Any

import gymnasium as gym
import torch
from tensordict import TensorDictBase
from torchrl.data import TensorSpec
from torchrl.envs import (
    Compose,
    DoubleToFloat,
    EnvBase,
    GymWrapper,
    InitTracker,
    ObservationNorm,
    RenameTransform,
    RewardSum,
    StepCounter,
    TransformedEnv,
)
from torchrl.envs.transforms import VecNormV2

import envs as _registered_envs  # noqa: F401  (registers our gymnasium ids)
from envs.perturb.config import unperturbed
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.info_reader import NumpyInfoReader, info_spec_from_sample
from nrnh_torchrl.core.plain import plain
from nrnh_torchrl.core.running_norm import LeanVecNorm

OBS_KEY = "observation"
# the un-normalised observation a training env also returns when ``obs_norm.replay: raw`` (see
# :func:`raw_replay`): off-policy replay stores it and normalises sampled batches with the current statistics
RAW_OBS_KEY = "raw_observation"
REPLAY_MODES = ("raw", "normalized")


def raw_replay(obs_norm: Mapping | None) -> bool:
    """Whether replay should hold raw observations, normalised when sampled (``obs_norm.replay: raw``).

    Running statistics drift while an agent learns (on SphereNav stage 1 the goal-distance mean moves from about 3.0
    to 3.8 between 100k and 150k frames). Observations normalised at collection time and kept in a replay
    buffer then mean different things in one batch; storing raw ones and normalising at sample time with the
    current statistics keeps every batch consistent with what the policy now sees.
    """
    if obs_norm is None or not obs_norm.get("enabled", True):
        return False
    mode = obs_norm.get("replay", "normalized")
    if mode not in REPLAY_MODES:
        raise ConfigError(f"obs_norm.replay={mode!r} is invalid; allowed: {', '.join(REPLAY_MODES)}")
    return mode == "raw"


def reward_terms(reward_cfg: Mapping) -> dict[str, Any]:
    """The reward's terms with those named by ``reward.ablate`` (a name or a list) at weight 0.

    One sweep can then remove each term in turn: ``-m reward.ablate=null,progress,safety seed=1,2,3``.
    """
    terms = plain(reward_cfg["terms"])
    ablate = plain(reward_cfg.get("ablate"))
    names = [] if ablate is None else [ablate] if isinstance(ablate, str) else list(ablate)
    for name in names:
        if name not in terms:
            raise ConfigError(f"reward.ablate names {name!r}, which reward {reward_cfg.get('name')!r} does not have; "
                              f"its terms: {', '.join(terms)}")
        terms[name] = {**terms[name], "weight": 0.0}
    return terms


def gym_kwargs(env_cfg: Mapping, reward_cfg: Mapping | None) -> dict[str, Any]:
    """Keyword arguments for ``gymnasium.make``: the env params, plus ``reward`` terms for our envs."""
    kwargs = dict(plain(env_cfg.get("params")) or {})
    if "perturb" in kwargs and unperturbed(kwargs["perturb"]):
        del kwargs["perturb"]  # every option off: no env is asked to read it (gym envs other than ours cannot)
    if env_cfg.get("accepts_reward", True) and reward_cfg is not None and reward_cfg.get("terms") is not None:
        kwargs["reward"] = reward_terms(reward_cfg)
    return kwargs


def make_gym_env(env_cfg: Mapping, reward_cfg: Mapping | None) -> gym.Env:
    """Build the bare gymnasium env, turning its ValueErrors into ConfigErrors that name the config."""
    env_id = env_cfg["id"]
    try:
        return gym.make(env_id, disable_env_checker=True, **gym_kwargs(env_cfg, reward_cfg))
    except gym.error.Error as exc:
        raise ConfigError(f"env.id={env_id!r}: {exc}") from exc
    except (ValueError, TypeError) as exc:
        raise ConfigError(f"env={env_cfg.get('name', env_id)!r} (env.params / reward.terms): {exc}") from exc


def wrapped_gym_env(env_cfg: Mapping, reward_cfg: Mapping | None, seed: int) -> GymWrapper:
    """One gymnasium env as a TorchRL env, reading the entries of its ``info`` dict (found at a first reset)."""
    return _wrap_with_info(make_gym_env(env_cfg, reward_cfg), seed, ())


def _wrap_with_info(gym_env: gym.Env | gym.vector.VectorEnv, seed: int, batch_size: tuple[int, ...]) -> GymWrapper:
    """``gym_env`` in a ``GymWrapper`` that reads the entries its ``info`` dict has at a first reset (seeded)."""
    _, sample_info = gym_env.reset(seed=seed)
    base = GymWrapper(gym_env)
    spec = info_spec_from_sample(sample_info, batch_size=batch_size)
    if len(spec.keys()):
        base.set_info_dict_reader(NumpyInfoReader(list(spec.keys()), spec=spec))
    return base


def batched_gym_env(env_cfg: Mapping, reward_cfg: Mapping | None, seed: int, num_envs: int) -> GymWrapper:
    """``num_envs`` gymnasium envs stepped in lockstep as one TorchRL env of batch size ``[num_envs]``.

    gymnasium's ``SyncVectorEnv`` steps the copies in this process, with its autoreset off: torchrl resets each copy
    when its episode ends (a partial reset, ``options={"reset_mask": ...}``), so every step's next observation is
    the copy's own, final ones included. One ``GymWrapper`` call and one pass of the transforms serve all copies,
    which is what makes a frame cheaper than through torchrl's ``SerialEnv`` (a wrapper and a TensorDict per copy;
    ``benchmarks/torchrl_env_step.py --num-envs`` measures both). Copy k is seeded with ``seed + k``, gymnasium's
    convention for vector envs.
    """
    vector = gym.vector.SyncVectorEnv([partial(make_gym_env, env_cfg, reward_cfg)] * num_envs,
                                      autoreset_mode=gym.vector.AutoresetMode.DISABLED)
    return _wrap_with_info(vector, seed, (num_envs,))


def make_env(
    env_cfg: Mapping,
    reward_cfg: Mapping | None,
    seed: int,
    obs_norm: Mapping | None = None,
    frozen_norm: bool = False,
    lean_norm: bool = True,
    num_envs: int = 1,
) -> TransformedEnv:
    """TorchRL env with StepCounter, InitTracker, DoubleToFloat, RewardSum and (optionally) observation norm.

    Training envs get VecNormV2 running statistics (as :class:`LeanVecNorm`: the same maths, a fraction of the
    cost). ``frozen_norm=True`` gives an ObservationNorm instead, whose loc/scale :func:`copy_obs_stats` sets
    from a training env: an affine map, for evaluation envs that must not update statistics anyway.
    ``lean_norm=False`` gives torchrl's own VecNormV2 (benchmarks and tests compare the two).
    ``num_envs > 1`` steps that many copies in lockstep as one batched env (:func:`batched_gym_env`, batch size
    ``[num_envs]``, copy k seeded with ``seed + k``), under one set of transforms.
    """
    if num_envs > 1:
        base = batched_gym_env(env_cfg, reward_cfg, seed, num_envs)
    else:
        base = wrapped_gym_env(env_cfg, reward_cfg, seed)
    transforms = [StepCounter(), InitTracker(), DoubleToFloat(), RewardSum()]
    if obs_norm is not None and obs_norm.get("enabled", True):
        dim = base.observation_spec[OBS_KEY].shape  # also right for Dict spaces (their "observation" entry)
        if frozen_norm:
            transforms.append(ObservationNorm(loc=torch.zeros(dim), scale=torch.ones(dim), in_keys=[OBS_KEY],
                                              standard_normal=True))
        else:
            if raw_replay(obs_norm):
                transforms.append(RenameTransform([OBS_KEY], [RAW_OBS_KEY], create_copy=True))
            running = LeanVecNorm if lean_norm else VecNormV2
            # a batched env's copies share one set of statistics (reduced over the batch dimension)
            transforms.append(running(in_keys=[OBS_KEY], decay=float(obs_norm.get("decay", 0.9999)),
                                      reduce_batch_dims=num_envs > 1))
    env = TransformedEnv(base, Compose(*transforms))
    env.set_seed(seed)
    return env


def obs_normalizer(env: TransformedEnv) -> VecNormV2 | ObservationNorm | None:
    """The env's observation normaliser (VecNormV2 or a frozen ObservationNorm), if it has one."""
    for t in env.transform:
        if isinstance(t, VecNormV2 | ObservationNorm):
            return t
    return None


def copy_obs_stats(src: TransformedEnv, dst: TransformedEnv) -> None:
    """Give ``dst`` the current observation statistics of the training env ``src`` (frozen in ``dst``)."""
    a, b = obs_normalizer(src), obs_normalizer(dst)
    if a is None or b is None:
        return
    if isinstance(b, VecNormV2):
        b.load_state_dict(a.state_dict())
        b.freeze()
        return
    frozen = a.to_observation_norm() if isinstance(a, VecNormV2) else a
    with torch.no_grad():
        b.loc.copy_(frozen.loc)
        b.scale.copy_(frozen.scale)


class UnbatchedView:
    """The specs of one copy of a batched env (``make_env(num_envs=N)``), for building networks and losses whose
    modules must not take the batch dimension into their shapes; an unbatched env is its own view."""

    def __init__(self, env: EnvBase) -> None:
        self.env = env
        self.batched = bool(env.batch_size)

    @property
    def action_spec(self) -> TensorSpec:
        return self.env.action_spec[0] if self.batched else self.env.action_spec

    @property
    def observation_spec(self) -> TensorSpec:
        return self.env.observation_spec[0] if self.batched else self.env.observation_spec

    def fake_tensordict(self) -> TensorDictBase:
        fake = self.env.fake_tensordict()
        return fake[0] if self.batched else fake


def gym_unwrapped(env: TransformedEnv) -> gym.Env:
    """The gymnasium env inside a TorchRL env made by :func:`make_env` (the first copy of a batched one)."""
    return gym_envs(env)[0]


def gym_envs(env: TransformedEnv) -> list[gym.Env]:
    """Every gymnasium env inside a TorchRL env made by :func:`make_env`: one, or ``num_envs`` copies."""
    return [wrapped.unwrapped for wrapped in _wrapped_gym_envs(env)]


def _wrapped_gym_envs(env: TransformedEnv) -> list[gym.Env]:
    """The gymnasium envs inside, with their wrappers (time limit included): one, or the vector env's copies."""
    inner = env.base_env._env
    return list(inner.envs) if isinstance(inner, gym.vector.SyncVectorEnv) else [inner]


def episode_step_limit(env: TransformedEnv | gym.Env) -> int:
    """The most steps one episode of ``env`` takes: its gymnasium time limit, else the env's own ``max_steps``.

    Evaluation steps the bare simulator, without gymnasium's TimeLimit wrapper, so it caps each episode here; an
    env with neither limit would never end an episode that does not terminate, and is refused in one line.
    """
    gym_env = _wrapped_gym_envs(env)[0] if isinstance(env, TransformedEnv) else env
    limit = gym_env.spec.max_episode_steps if gym_env.spec is not None else None
    if limit is None:
        inner = gym_env.unwrapped
        limit = getattr(getattr(inner, "config", None), "max_steps", None) or getattr(inner, "max_steps", None)
    if limit is None:
        name = gym_env.spec.id if gym_env.spec is not None else type(gym_env.unwrapped).__name__
        raise ConfigError(f"env {name!r} has no time limit (no max_episode_steps, no max_steps): an evaluation "
                          "episode that never terminates would never end; register it with max_episode_steps")
    return int(limit)


def reward_term_names(env: TransformedEnv) -> list[str]:
    """Names of the reward terms the env reports in ``info['episode_reward_terms']`` (empty if none)."""
    return list(getattr(gym_unwrapped(env), "reward_term_names", []) or [])


def action_kind(env: TransformedEnv) -> str:
    """'continuous' or 'discrete', from the action spec's domain."""
    return "discrete" if env.action_spec.domain == "discrete" else "continuous"
