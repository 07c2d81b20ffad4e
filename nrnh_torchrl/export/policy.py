"""Off-policy checkpoints (SAC / TD3 / DDPG) → one plain module: raw observation [B, D] → action [B, A].

Training normalises observations with VecNormV2 and keeps the actor inside TensorDict wrappers; the robot has
neither. :class:`DeployedPolicy` folds the frozen statistics ((obs − loc) / scale, the same float operations as
VecNormV2) and the deterministic action (tanh of the actor's first A outputs mapped to the action bounds: SAC's
TanhNormal mode, TD3/DDPG's TanhModule) around a plain copy of the actor MLP.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from tensordict import TensorDict
from torch import nn
from torchrl.envs import TransformedEnv
from torchrl.envs.transforms import VecNormV2
from torchrl.envs.utils import ExplorationType, set_exploration_type
from torchrl.modules import TanhModule

from nrnh_torchrl.algorithms import build_algorithm
from nrnh_torchrl.algorithms.base import AlgorithmParts
from nrnh_torchrl.core.envs import make_env, make_gym_env, obs_normalizer
from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.evaluation.policy_io import LoadedCheckpoint, resolve_checkpoint
from nrnh_torchrl.export.formats import Graph

EXPORTABLE_ALGOS = ("sac", "td3", "ddpg")


class DeployedPolicy(nn.Module):
    """Raw observation → deterministic action, with the observation statistics and action bounds as buffers."""

    def __init__(self, net: nn.Sequential, obs_loc: torch.Tensor, obs_scale: torch.Tensor, low: torch.Tensor,
                 high: torch.Tensor, clamp: bool = False, rescale: bool = True) -> None:
        super().__init__()
        self.net = net
        self.register_buffer("obs_loc", obs_loc.detach().clone().float())
        self.register_buffer("obs_scale", obs_scale.detach().clone().float())
        self.register_buffer("low", low.detach().clone().float())
        self.register_buffer("high", high.detach().clone().float())
        self.action_dim = int(low.shape[-1])
        self.clamp, self.rescale = bool(clamp), bool(rescale)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        x = (obs - self.obs_loc) / self.obs_scale
        a = torch.tanh(self.net(x)[..., : self.action_dim])
        if self.clamp:
            eps = torch.finfo(a.dtype).resolution
            a = a.clamp(-1 + eps, 1 - eps)
        if self.rescale:
            a = self.low + (self.high - self.low) * (a + 1) / 2
        return a


def plain_mlp(mlp: nn.Module) -> nn.Sequential:
    """A copy of torchrl's MLP as ``nn.Sequential`` of Linear layers and activations (nothing torchrl-specific)."""
    layers = []
    for child in mlp.children():
        if not isinstance(child, nn.Linear) and (any(True for _ in child.parameters())
                                                 or not type(child).__module__.startswith("torch.nn.modules")):
            raise ConfigError(f"actor layer {type(child).__name__} cannot be exported; allowed: Linear and torch.nn "
                             "activations")
        layers.append(copy.deepcopy(child))
    return nn.Sequential(*layers)


def observation_stats(env: object, dim: int) -> tuple[torch.Tensor, torch.Tensor, str]:
    """Frozen loc / scale of the env's observation normaliser (identity if it has none) and where they came from."""
    norm = obs_normalizer(env)
    if norm is None:
        return torch.zeros(dim), torch.ones(dim), "none (checkpoint trained without obs_norm)"
    frozen = norm.to_observation_norm() if isinstance(norm, VecNormV2) else norm
    kind = "VecNormV2 running statistics" if isinstance(norm, VecNormV2) else "ObservationNorm"
    return frozen.loc.detach().reshape(dim), frozen.scale.detach().reshape(dim), f"folded in ({kind})"


@dataclass
class Agent:
    """The checkpoint's own env (frozen observation statistics) and its algorithm with the trained weights."""

    env: TransformedEnv
    parts: AlgorithmParts


def restore(ckpt: LoadedCheckpoint, seed: int) -> Agent:
    """Rebuild env and algorithm from the checkpoint's config and load the loss weights and VecNormV2 statistics.

    Unlike ``evaluation.policy_io.restore_agent`` there is no cross-env compatibility check: the env is the
    checkpoint's own (and that check cannot read Dict observation spaces such as the car's).
    """
    cfg, state = ckpt.config, ckpt.state
    algo = cfg["algo"]["name"]
    if algo not in EXPORTABLE_ALGOS:
        raise ConfigError(f"checkpoint {ckpt.path} is algo={algo!r}, which cannot be exported; allowed: "
                          f"{', '.join(EXPORTABLE_ALGOS)}")
    env = make_env(cfg["env"], cfg.get("reward"), seed, cfg["obs_norm"])
    try:
        parts = build_algorithm(cfg["algo"], env)
        parts.loss.load_state_dict(state["learner"]["loss"])
        norm = obs_normalizer(env)
        if norm is not None:
            if state.get("obs_norm") is not None:
                norm.load_state_dict(state["obs_norm"])
            norm.freeze()
    except (RuntimeError, KeyError, TypeError) as exc:
        env.close()
        raise CheckpointError(f"checkpoint {ckpt.path} does not load into its own algorithm config: {exc}") from exc
    except BaseException:
        env.close()
        raise
    return Agent(env, parts)


def deployed_policy(agent: Agent, algo: str) -> tuple[DeployedPolicy, str]:
    """Build :class:`DeployedPolicy` from a restored agent's evaluation policy; returns it and the norm source."""
    if algo not in EXPORTABLE_ALGOS:
        raise ConfigError(f"algo={algo!r} cannot be exported; allowed: {', '.join(EXPORTABLE_ALGOS)}")
    params_module, tanh = agent.parts.eval_policy.module[0], agent.parts.eval_policy.module[1]
    if not isinstance(tanh, TanhModule):
        raise ConfigError(f"algo={algo!r}: expected a TanhModule after the actor network, got {type(tanh).__name__}")
    net = params_module.module
    mlp = net[0] if algo == "sac" else net  # SAC: Sequential(MLP, NormalParamExtractor); loc = first half
    key = tanh.out_keys[0]
    low, high = getattr(tanh, f"{key}_low"), getattr(tanh, f"{key}_high")
    dim = agent.env.observation_spec["observation"].shape[-1]
    loc, scale, source = observation_stats(agent.env, dim)
    low = low.expand(agent.env.action_spec.shape[-1])
    high = high.expand(agent.env.action_spec.shape[-1])
    module = DeployedPolicy(plain_mlp(mlp), loc, scale, low, high, clamp=tanh.clamp,
                            rescale=bool(tanh.non_trivial[key]))
    return module.eval(), source


def real_observations(ckpt: LoadedCheckpoint, n: int, seed: int) -> torch.Tensor:
    """``n`` raw observations from the checkpoint's own env driven by uniformly random actions."""
    cfg = ckpt.config
    env = make_gym_env(cfg["env"], cfg.get("reward"))
    rng = np.random.default_rng(seed)
    env.action_space.seed(seed)
    out = []
    try:
        obs, _ = env.reset(seed=seed)
        while len(out) < n:
            out.append(np.asarray(obs["observation"] if isinstance(obs, dict) else obs, dtype=np.float32))
            obs, _, terminated, truncated, _ = env.step(env.action_space.sample())
            if terminated or truncated:
                obs, _ = env.reset(seed=int(rng.integers(2**31)))
    finally:
        env.close()
    return torch.from_numpy(np.stack(out)) if out else torch.zeros(0, 0)


def eval_policy_actions(agent: Agent, obs: torch.Tensor) -> torch.Tensor:
    """What training's own stack does with raw ``obs``: the env's frozen normaliser, then ``parts.eval_policy``."""
    td = TensorDict({"observation": obs.clone()}, batch_size=obs.shape[:1])
    norm = obs_normalizer(agent.env)
    if norm is not None:
        td = norm._step(td, td) if isinstance(norm, VecNormV2) else norm._call(td)  # frozen: no statistics update
    with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
        return agent.parts.eval_policy(td)["action"]


@dataclass
class LoadedPolicy:
    """Everything the export needs from an off-policy checkpoint."""

    checkpoint: LoadedCheckpoint
    agent: Agent
    module: DeployedPolicy
    normalisation: str

    def close(self) -> None:
        self.agent.env.close()


def load_policy(target: str | Path, seed: int = 0) -> LoadedPolicy:
    """``checkpoint=`` (file or run dir) → the deployed module, plus the restored agent to check it against."""
    ckpt = resolve_checkpoint(target)
    agent = restore(ckpt, seed)
    try:
        module, source = deployed_policy(agent, ckpt.config["algo"]["name"])
    except BaseException:
        agent.env.close()
        raise
    return LoadedPolicy(ckpt, agent, module, source)


def policy_graph(policy: LoadedPolicy, real: int, seed: int) -> Graph:
    """The policy's Graph: one decision to time, 256 random and ``real`` env observations to check."""
    module = policy.module
    dim = module.obs_loc.shape[-1]
    gen = torch.Generator().manual_seed(seed)
    random_obs = module.obs_loc + module.obs_scale * torch.randn(256, dim, generator=gen)
    real_obs = real_observations(policy.checkpoint, real, seed) if real > 0 else None
    return Graph(
        name="policy",
        module=module,
        input_names=("observation",),
        output_names=("action",),
        example=(random_obs[:1].clone(),),
        random_inputs=[(random_obs,)],
        real_inputs=[(real_obs,)] if real_obs is not None else [],
        batch_axis=True,
    )
