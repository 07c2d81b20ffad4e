"""Rebuild a trained agent from its checkpoint for another env: the deterministic policy that evaluation runs.

A checkpoint stores the full training config, so the algorithm is rebuilt from it (networks, loss,
optimisers) on the target env and the learner and observation statistics are loaded. The target env must
give observations of the shape (and, for SphereNav, the feature layout) the agent was trained on.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from tensordict.nn import TensorDictModuleBase
from torchrl.envs import TransformedEnv

from nrnh_torchrl.algorithms import build_algorithm
from nrnh_torchrl.algorithms.base import AlgorithmParts
from nrnh_torchrl.core.checkpoint import CKPT_DIR, CheckpointManager, load_checkpoint, one_line
from nrnh_torchrl.core.envs import make_env, make_gym_env, obs_normalizer, reward_term_names
from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.core.learner import Learner
from nrnh_torchrl.evaluation.critic_guided import MEAN, ActionSelection, selection_policy
from nrnh_torchrl.zoo.manifest import is_zoo
from nrnh_torchrl.zoo.manifest import resolve as resolve_zoo


@dataclass(frozen=True)
class LoadedCheckpoint:
    """A checkpoint file and its contents; ``config`` is the training config stored in it."""

    path: Path
    state: dict

    @property
    def config(self) -> dict:
        return self.state["config"]

    @property
    def frames(self) -> int:
        return int(self.state.get("progress", {}).get("frames", 0))

    @cached_property
    def observation_layout(self) -> tuple[tuple[int, ...], tuple | None]:
        """Observation shape and feature list of the env it was trained on (built once, briefly)."""
        return observation_layout(self.config["env"], self.config.get("reward"))


def resolve_checkpoint(target: str | Path | None) -> LoadedCheckpoint:
    """``checkpoint=``: a checkpoint file, a run folder whose newest good checkpoint is taken, or ``zoo:<name>`` (a
    shipped agent, its files verified against the zoo manifest)."""
    if target is None or str(target) == "":
        raise CheckpointError("checkpoint=null: give a checkpoint file, a run folder or zoo:<name> (checkpoint=<path>)")
    if is_zoo(str(target)):
        _, path = resolve_zoo(str(target), kinds=("offpolicy",))
        return LoadedCheckpoint(path, load_checkpoint(path))
    path = Path(target).expanduser()
    trifold_dir = path if path.is_dir() else path.parent.parent
    if (trifold_dir / "trifold_config.json").is_file():
        raise CheckpointError(f"checkpoint={path} is a tri-fold (car) run: its phases are evaluated by the run "
                              "itself (summary.json, phase_results); evaluate.py's suites take SphereNav checkpoints")
    if path.is_dir():
        found = CheckpointManager(path).latest_good()
        if found is None:
            stages = sorted(p.parent.name for p in path.glob(f"*/{CKPT_DIR}") if CheckpointManager(p.parent).list())
            hint = f"; its stage folders with checkpoints: {', '.join(stages)}" if stages else ""
            raise CheckpointError(f"checkpoint={path}: no loadable checkpoint in {path / CKPT_DIR}{hint}")
        path, state = found
    elif not path.exists():
        raise CheckpointError(f"checkpoint={path}: no such checkpoint file or run folder")
    else:
        state = load_checkpoint(path)
    kind = state["config"]["algo"].get("kind", "offpolicy")
    if kind != "offpolicy":
        raise ConfigError(f"checkpoint {path} is of algo.kind={kind!r}; evaluate.py supports: offpolicy")
    return LoadedCheckpoint(path, state)


def observation_layout(env_cfg: Mapping, reward_cfg: Mapping | None) -> tuple[tuple[int, ...], tuple | None]:
    """Observation shape and (for SphereNav) feature list and frame of an env config, from a briefly built env.

    The frame is part of the layout: a goal-frame policy on world-frame observations of the same shape would
    act on turned inputs without any error.
    """
    env = make_gym_env(env_cfg, reward_cfg)
    try:
        config = getattr(env.unwrapped, "config", None)
        features = getattr(config, "observation", None)
        if features is None:
            return tuple(env.observation_space.shape), None
        return tuple(env.observation_space.shape), (*features, f"frame={getattr(config, 'frame', 'world')}")
    finally:
        env.close()


def check_compatible(ckpt: LoadedCheckpoint, env_cfg: Mapping) -> None:
    """Raise CheckpointError when ``env_cfg`` observes differently from the env the checkpoint was trained on."""
    trained_shape, trained_features = ckpt.observation_layout
    name = env_cfg.get("name", env_cfg.get("id"))
    trained_env = ckpt.config["env"]
    if _family(trained_env) != _family(env_cfg):  # another robot: its reward terms would not even build here
        shape, _ = observation_layout(env_cfg, None)
        raise CheckpointError(f"checkpoint {ckpt.path} is a {trained_env.get('id')} agent "
                              f"(env {trained_env.get('name')!r}, observations of shape {trained_shape}); env "
                              f"{name!r} is {env_cfg.get('id')} (observations of shape {shape})")
    shape, features = observation_layout(env_cfg, ckpt.config.get("reward"))
    if shape != trained_shape:
        raise CheckpointError(f"checkpoint {ckpt.path} was trained on observations of shape {trained_shape}; "
                              f"env {name!r} gives shape {shape}")
    if trained_features is not None and features is not None and features != trained_features:
        raise CheckpointError(f"checkpoint {ckpt.path} was trained on observation features and frame "
                              f"{list(trained_features)}; "
                              f"env {name!r} gives {list(features)}")


_ROBOT_OF_ID = {"SphereNav-v0": "spherenav", "SphereNavMixture-v0": "spherenav", "CarSearch-v0": "car",
                "UR3Reach-v0": "ur3"}


def _family(env_cfg: Mapping) -> str:
    """The robot an env config simulates (the curriculum's stage mixture is SphereNav too)."""
    env_id = str(env_cfg.get("id", ""))
    return _ROBOT_OF_ID.get(env_id, str(env_cfg.get("family") or env_id))


@dataclass
class RestoredAgent:
    """The target env (with the checkpoint's observation statistics) and the algorithm with its weights."""

    env: TransformedEnv
    parts: AlgorithmParts
    learner: Learner
    term_names: list[str]
    selection: ActionSelection = MEAN

    @cached_property
    def policy(self) -> TensorDictModuleBase:
        """The deterministic evaluation policy (use under ExplorationType.DETERMINISTIC), picked by ``selection``."""
        return selection_policy(self.parts, self.selection)


def restore_agent(ckpt: LoadedCheckpoint, env_cfg: Mapping, seed: int, freeze_obs_norm: bool = True,
                  selection: ActionSelection = MEAN) -> RestoredAgent:
    """Build ``env_cfg`` seeded with ``seed`` and the checkpoint's agent on it; frozen statistics by default."""
    check_compatible(ckpt, env_cfg)
    cfg, state = ckpt.config, ckpt.state
    env = make_env(env_cfg, cfg.get("reward"), seed, cfg["obs_norm"])
    try:
        parts = build_algorithm(cfg["algo"], env)
        learner = Learner(parts)
        learner.load_state_dict(state["learner"])
        for key, module in parts.extra_modules.items():
            module.load_state_dict(state["extra_modules"][key])
        norm = obs_normalizer(env)
        if norm is not None and state.get("obs_norm") is not None:
            norm.load_state_dict(state["obs_norm"])
        if norm is not None and freeze_obs_norm:
            norm.freeze()
    except BaseException as exc:
        env.close()
        if isinstance(exc, RuntimeError | KeyError | ValueError) and not isinstance(exc, ConfigError | CheckpointError):
            raise CheckpointError(f"checkpoint {ckpt.path} does not load into its own algorithm config: "
                                  f"{one_line(exc)}") from exc
        raise
    return RestoredAgent(env, parts, learner, reward_term_names(env), selection)
