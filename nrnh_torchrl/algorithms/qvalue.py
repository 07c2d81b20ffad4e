"""Pieces shared by the discrete-action value methods (DQN, Deep SARSA): Q-network, annealed ε-greedy, parts.

Table 2 gives no network size, exploration schedule or target-copy period; they are config values
(``hidden_sizes``, ``epsilon.{start,end,anneal_frames}``, ``target_update_interval``).
"""

from __future__ import annotations

from collections.abc import Mapping

import torch
from tensordict.nn import TensorDictSequential
from torchrl.envs import EnvBase
from torchrl.modules import EGreedyModule, QValueActor
from torchrl.objectives import HardUpdate, LossModule

from nrnh_torchrl.algorithms.base import AlgorithmParts, OptimGroup, adam
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.models.actor_critic import OBS, materialize, relu_mlp


def q_value_actor(env: EnvBase, hidden_sizes: list[int]) -> QValueActor:
    """Greedy Q(s, ·) actor over the env's one-hot action spec (ReLU MLP, one output per action)."""
    spec = env.action_spec
    actor = QValueActor(relu_mlp(spec.shape[-1], hidden_sizes), in_keys=[OBS], spec=spec)
    materialize(env.fake_tensordict(), actor)
    return actor


class EpsilonSchedule:
    """ε falls linearly from ``start`` to ``end`` over ``anneal_frames`` collected frames, then stays."""

    def __init__(self, module: EGreedyModule, start: float, end: float, anneal_frames: int) -> None:
        if not 0.0 <= end <= start <= 1.0:
            raise ConfigError(f"algo.epsilon start={start!r}, end={end!r} are invalid; expected 0 <= end <= start <= 1")
        if int(anneal_frames) < 1:
            raise ConfigError(f"algo.epsilon.anneal_frames={anneal_frames!r} is invalid; expected an integer >= 1")
        self.module, self.start, self.end, self.anneal = module, float(start), float(end), int(anneal_frames)

    def value(self, frames: int) -> float:
        return max(self.end, self.start - (self.start - self.end) * frames / self.anneal)

    def __call__(self, frames: int) -> None:
        self.module.eps.copy_(torch.tensor(self.value(frames)))


def value_method_parts(
    cfg: Mapping, env: EnvBase, actor: QValueActor, loss: LossModule, **hooks: object
) -> AlgorithmParts:
    """ε-greedy exploration around ``actor``, Adam on the loss's ``loss`` entry, a hard target copy."""
    eps = cfg["epsilon"]
    egreedy = EGreedyModule(env.action_spec, eps_init=float(eps["start"]), eps_end=float(eps["end"]),
                            annealing_num_steps=int(eps["anneal_frames"]))
    schedule = EpsilonSchedule(egreedy, eps["start"], eps["end"], eps["anneal_frames"])
    return AlgorithmParts(
        loss=loss,
        explore_policy=TensorDictSequential(actor, egreedy),
        eval_policy=actor,
        groups={"value": OptimGroup(adam(loss.value_network_params.values(True, True), cfg["lr"]), ("loss",))},
        target_updater=HardUpdate(loss, value_network_update_interval=int(cfg["target_update_interval"])),
        action_space="discrete",
        on_batch=schedule,
        extra_modules={"egreedy": egreedy},
        **hooks,
    )
