"""DDPG with torchrl's stock ``DDPGLoss`` and Gaussian exploration noise."""

from __future__ import annotations

from collections.abc import Mapping

from torchrl.envs import EnvBase
from torchrl.objectives import DDPGLoss, ValueEstimators

from nrnh_torchrl.algorithms.base import AlgorithmParts
from nrnh_torchrl.algorithms.exploration import deterministic_policy_parts
from nrnh_torchrl.algorithms.fast_losses import ddpg_losses
from nrnh_torchrl.algorithms.registry import ALGORITHMS
from nrnh_torchrl.models.actor_critic import deterministic_actor, materialize, q_critic


@ALGORITHMS.register("ddpg")
def build_ddpg(cfg: Mapping, env: EnvBase) -> AlgorithmParts:
    actor = deterministic_actor(env.action_spec, cfg["hidden_sizes"])
    critic = q_critic(cfg["hidden_sizes"], bool(cfg.get("critic_layer_norm", False)))
    materialize(env.fake_tensordict(), actor, critic)
    loss = DDPGLoss(actor, critic, loss_function=cfg.get("loss_function", "l2"), delay_actor=True, delay_value=True)
    loss.make_value_estimator(ValueEstimators.TD0, gamma=float(cfg["gamma"]))
    critic_params = loss.value_network_params.values(True, True)
    return deterministic_policy_parts(cfg, env, actor, loss, critic_params, "loss_value",
                                      fast_losses=ddpg_losses(loss))


build_ddpg.action_spaces = ("continuous",)
