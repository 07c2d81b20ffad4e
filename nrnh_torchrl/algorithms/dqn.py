"""DQN (paper eq. 5) with torchrl's stock ``DQNLoss``: TD(0) targets from a periodically copied target net."""

from __future__ import annotations

from collections.abc import Mapping

from torchrl.envs import EnvBase
from torchrl.objectives import DQNLoss, ValueEstimators

from nrnh_torchrl.algorithms.base import AlgorithmParts
from nrnh_torchrl.algorithms.qvalue import q_value_actor, value_method_parts
from nrnh_torchrl.algorithms.registry import ALGORITHMS


@ALGORITHMS.register("dqn")
def build_dqn(cfg: Mapping, env: EnvBase) -> AlgorithmParts:
    actor = q_value_actor(env, cfg["hidden_sizes"])
    loss = DQNLoss(actor, action_space=env.action_spec, delay_value=True,
                   double_dqn=bool(cfg.get("double_dqn", False)), loss_function=cfg.get("loss_function", "l2"))
    loss.make_value_estimator(ValueEstimators.TD0, gamma=float(cfg["gamma"]))
    return value_method_parts(cfg, env, actor, loss)


build_dqn.action_spaces = ("discrete",)
