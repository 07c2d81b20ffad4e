"""Deep SARSA (paper eq. 6): DQN's network and replay, but the target bootstraps on the next action taken.

target = r + γ (1 − terminated) Q_target(s', a'), with a' the action the behaviour policy actually took in s'
(stored as ``("next", "action")``), not argmax Q. The collector hands over consecutive frames of one env, so a'
of a batch's last frame is the first action of the next batch: :class:`NextActionCarry` holds that frame back
until then. A transition cut by the time limit (truncated, not terminated) has no a' (the env was reset), so it
is dropped rather than bootstrapped on a made-up action.
"""

from __future__ import annotations

from collections.abc import Mapping

import torch
from tensordict import TensorDict, TensorDictBase, TensorDictParams
from tensordict.nn import TensorDictModule
from torchrl.envs import EnvBase
from torchrl.objectives import LossModule
from torchrl.objectives.utils import distance_loss

from nrnh_torchrl.algorithms.base import AlgorithmParts
from nrnh_torchrl.algorithms.qvalue import q_value_actor, value_method_parts
from nrnh_torchrl.algorithms.registry import ALGORITHMS

NEXT_ACTION = ("next", "action")


class DeepSarsaLoss(LossModule):
    """Squared (or smooth-L1) error between Q(s, a) and the on-policy TD(0) target above."""

    value_network: TensorDictModule
    value_network_params: TensorDictParams
    target_value_network_params: TensorDictParams

    def __init__(self, value_network: TensorDictModule, *, gamma: float, loss_function: str = "l2") -> None:
        super().__init__()
        self.convert_to_functional(value_network, "value_network", create_target_params=True)
        self.gamma = float(gamma)
        self.loss_function = loss_function

    def _action_values(self, td: TensorDictBase, params: TensorDictParams) -> torch.Tensor:
        # a shallow copy: the Q-actor also writes its greedy "action", which must not replace the stored one
        td = td.clone(False)
        with params.to_module(self.value_network):
            self.value_network(td)
        return td["action_value"]

    def forward(self, tensordict: TensorDictBase) -> TensorDict:
        q = (self._action_values(tensordict, self.value_network_params) * tensordict["action"]).sum(-1)
        nxt = tensordict["next"]
        with torch.no_grad():
            q_next = (self._action_values(nxt, self.target_value_network_params) * nxt["action"]).sum(-1)
            live = (~nxt["terminated"].reshape(q.shape)).to(q.dtype)
            target = nxt["reward"].reshape(q.shape) + self.gamma * live * q_next
        loss = distance_loss(q, target, self.loss_function).mean()
        return TensorDict({"loss": loss, "td_error": (q - target).detach().abs().mean()}, batch_size=[])


class NextActionCarry:
    """Writes a' into each transition of a stream of consecutive frames, carrying the last one to the next batch."""

    def __init__(self) -> None:
        self._pending: TensorDictBase | None = None

    def __call__(self, batch: TensorDictBase) -> TensorDictBase:
        if self._pending is not None:
            batch = torch.cat([self._pending, batch], 0)
        n = batch.shape[0]
        done = batch["next", "done"].reshape(n)
        terminated = batch["next", "terminated"].reshape(n)
        action = batch["action"]
        keep = ~(done & ~terminated)
        if done[-1]:
            self._pending = None
        else:
            self._pending = batch[-1:].clone()
            keep[-1] = False
        next_action = action.clone()  # terminal rows keep a placeholder: their target does not bootstrap
        live = ~done[:-1]
        next_action[:-1][live] = action[1:][live]
        batch.set(NEXT_ACTION, next_action)
        return batch[keep]


@ALGORITHMS.register("deep_sarsa")
def build_deep_sarsa(cfg: Mapping, env: EnvBase) -> AlgorithmParts:
    actor = q_value_actor(env, cfg["hidden_sizes"])
    loss = DeepSarsaLoss(actor, gamma=float(cfg["gamma"]), loss_function=cfg.get("loss_function", "l2"))
    return value_method_parts(cfg, env, actor, loss, batch_postproc=NextActionCarry(), extra_replay_keys=(NEXT_ACTION,))


build_deep_sarsa.action_spaces = ("discrete",)
