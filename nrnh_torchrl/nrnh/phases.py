"""One tri-fold phase: act → store → update → learning level → stop rule (paper §2.3–2.5, Fig. 1).

A phase is its loss module plus a stop rule. :func:`phase_parts` turns a phase's config into the same
:class:`AlgorithmParts` the DRL loop uses (a loss, an acting policy, optimiser groups, a target updater), so SSL,
USL, NRNH-AR's DRL and the stock TorchRL algorithms (DDPG, TD3, SAC, DQN) all run through :func:`run_phase`.

Every iteration is one decision of the robot and (once the buffer holds ``warmup`` transitions) one update on a
batch of ``batch_size`` from the experience buffer; the learning level moves once per update. The phase ends when
the level has been at its top for T consecutive iterations (if ``stop_on_level``) or its budget of steps or
episodes runs out; which one happened is recorded.
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field

import torch
from tensordict import TensorDictBase
from torchrl.data import TensorDictReplayBuffer
from torchrl.envs import EnvBase
from torchrl.envs.utils import ExplorationType, set_exploration_type

from nrnh_torchrl.algorithms import build_algorithm
from nrnh_torchrl.algorithms.base import AlgorithmParts, OptimGroup, adam
from nrnh_torchrl.algorithms.exploration import gaussian_exploration
from nrnh_torchrl.core.learner import Learner
from nrnh_torchrl.nrnh.handover import TwinNets, load_into_stock_, reinit_
from nrnh_torchrl.nrnh.learning_level import LearningLevel, agreement
from nrnh_torchrl.nrnh.losses import NRNHDRLLoss, SSLLoss, USLLoss
from nrnh_torchrl.nrnh.ssl_policy import SafeRandomPolicy

log = logging.getLogger(__name__)
PHASE_LOSSES = ("ssl", "usl", "drl")
CRITIC_LOSS_KEYS = ("loss_critic", "loss_qvalue", "loss_value", "loss")
REPLAY_KEYS = ("observation", "action", ("next", "observation"), ("next", "reward"), ("next", "done"),
               ("next", "terminated"))


@dataclass
class PhaseResult:
    """What a phase did, with the paper's Table 4 quantities."""

    name: str
    steps: int = 0
    episodes: int = 0
    updates: int = 0
    successes: int = 0
    stopped_by: str = "budget"
    # steps (= experiences added) when the level first held for T iterations; None if it never did
    converged_at_step: int | None = None
    buffer_size: int = 0
    level_final: float = 0.0
    oscillation: float = 0.0
    cpu_util: float = 0.0
    cpu_share: float = 0.0
    wall_time_s: float = 0.0
    gpu_util: float | None = None
    reaction_delay_ms: float | None = None
    episode_returns: list[float] = field(default_factory=list)
    episode_success: list[bool] = field(default_factory=list)
    level_history: list[float] = field(default_factory=list)
    last_losses: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict:
        return asdict(self)


def _optim_groups(loss: torch.nn.Module, lr: float, actor_every: int) -> dict[str, OptimGroup]:
    return {
        "critic": OptimGroup(adam(loss.critic.parameters(), lr), ("loss_critic",)),
        "actor": OptimGroup(adam(loss.actor.parameters(), lr), ("loss_actor",), every=int(actor_every)),
    }


def _explorer(nets: TwinNets, env: EnvBase, sigma: float) -> torch.nn.Module:
    return gaussian_exploration(nets.actor, env.action_spec, sigma) if sigma > 0 else nets.actor


def phase_parts(name: str, spec: Mapping, nets: TwinNets, algo: Mapping, env: EnvBase, case_key: str,
                pretrained: bool) -> AlgorithmParts:
    """The loss, acting policy and optimisers of one phase (``spec`` = ``pipeline.<name>`` plus the env's
    ``actions``, whose order the continuous action's bins follow)."""
    loss_kind = spec["loss"]
    if loss_kind == "ssl":
        loss = SSLLoss(nets.actor, nets.critic, nets.real_critic, tau=spec["tau"], n_actions=len(spec["actions"]),
                       imitation_weight=spec.get("imitation_weight", 0.0))
        explore = SafeRandomPolicy(spec["safe_actions"], spec["actions"], case_key=case_key)
        return AlgorithmParts(loss, explore, nets.actor, _optim_groups(loss, spec["lr"], spec["actor_every"]), loss)
    if loss_kind == "usl":
        if spec.get("real_actor_init", "random") == "random":
            reinit_(nets.real_actor)
        loss = USLLoss(nets.actor, nets.critic, nets.real_actor, nets.real_critic, gamma=spec["gamma"],
                       tau=spec["tau"], critic_action=spec["critic_action"], mask_terminal=spec["mask_terminal"],
                       imitation_weight=spec.get("imitation_weight", 0.0))
        return AlgorithmParts(loss, _explorer(nets, env, spec["exploration_sigma"]), nets.actor,
                              _optim_groups(loss, spec["lr"], spec["actor_every"]), loss)
    if loss_kind != "drl":
        raise ValueError(f"pipeline.{name}.loss={loss_kind!r} is invalid; allowed: {', '.join(PHASE_LOSSES)}")
    if algo["name"] == "nrnh":
        loss = NRNHDRLLoss(nets.actor, nets.critic, nets.real_actor, nets.real_critic, gamma=algo["gamma"],
                           tau=algo["tau"], critic_action=algo["critic_action"], mask_terminal=algo["mask_terminal"],
                           imitation_weight=algo.get("imitation_weight", 0.0))
        return AlgorithmParts(loss, _explorer(nets, env, algo["exploration_sigma"]), nets.actor,
                              _optim_groups(loss, algo["lr"], algo["policy_delay"]), loss)
    parts = build_algorithm(algo, env)
    if pretrained:
        filled = load_into_stock_(parts.loss, nets)
        log.info("%s: pre-trained tri-fold weights loaded into %s", name, ", ".join(filled))
    return parts


def _critic_loss(losses: Mapping[str, float]) -> float:
    for key in CRITIC_LOSS_KEYS:
        if key in losses:
            return float(losses[key])
    raise KeyError(f"no critic loss among {sorted(losses)}; expected one of {CRITIC_LOSS_KEYS}")


def _gpu_util() -> float | None:
    if not torch.cuda.is_available():
        return None
    try:
        return float(torch.cuda.utilization())
    except Exception:  # pynvml missing: utilisation is unknown, not zero
        return None


def run_phase(name: str, spec: Mapping, env: EnvBase, parts: AlgorithmParts, level: LearningLevel,
              replay: TensorDictReplayBuffer, batch_size: int,
              log_fn: Callable[[dict, int], None] | None = None, step_offset: int = 0) -> PhaseResult:
    """Run one phase on ``env`` until its stop rule; the replay buffer is shared with the other phases."""
    budget = spec["budget"]
    max_steps, max_episodes = budget.get("steps"), budget.get("episodes")
    lvl = spec["level"]
    stop_on_level = bool(lvl.get("stop", True))
    warmup = max(int(spec.get("warmup", 1)), batch_size)
    learner = Learner(parts)
    result = PhaseResult(name)
    wall0, cpu0 = time.perf_counter(), time.process_time()
    td = env.reset()
    while True:
        with set_exploration_type(ExplorationType.RANDOM), torch.no_grad():
            td = parts.explore_policy(td)
        td, td_next = env.step_and_maybe_reset(td)
        replay.add(td.select(*REPLAY_KEYS).clone())
        result.steps += 1
        if len(replay) >= warmup:
            losses = learner.update(replay.sample(batch_size))
            result.updates += 1
            result.last_losses = losses
            if level.rule == "step":
                test, tolerance = lvl.get("agreement", "quality"), float(lvl.get("tolerance", 0.05))
                level.update(agree=agreement(losses, test, tolerance, float(lvl.get("action_fraction", 1.0))))
            else:
                level.update(critic_loss=_critic_loss(losses))
            if level.held and result.converged_at_step is None:
                result.converged_at_step = result.steps
            if log_fn is not None and result.updates % 25 == 0:
                log_fn({f"{name}/level": level.value, **{f"{name}/{k}": v for k, v in losses.items()}},
                       step_offset + result.steps)
        if bool(td["next", "done"]):
            _record_episode(result, td["next"])
            if log_fn is not None:
                log_fn({f"{name}/episode_return": result.episode_returns[-1],
                        f"{name}/episode_success": float(result.episode_success[-1])}, step_offset + result.steps)
        td = td_next
        if stop_on_level and level.held:
            result.stopped_by = "level"
            break
        if (max_steps is not None and result.steps >= int(max_steps)) or (
                max_episodes is not None and result.episodes >= int(max_episodes)):
            break
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    result.wall_time_s = wall
    result.cpu_util = cpu / max(wall, 1e-9)
    result.cpu_share = result.cpu_util / (os.cpu_count() or 1)
    result.gpu_util = _gpu_util()
    result.buffer_size = len(replay)
    result.level_final = level.value
    result.oscillation = level.oscillation
    result.level_history = list(level.history)
    return result


def _record_episode(result: PhaseResult, last: TensorDictBase) -> None:
    result.episodes += 1
    success = bool(last.get("success", torch.tensor(False)))
    result.successes += int(success)
    result.episode_success.append(success)
    result.episode_returns.append(float(last["episode_reward"]))
