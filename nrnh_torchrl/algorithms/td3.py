"""TD3 with torchrl's stock ``TD3Loss``: clipped double Q, target smoothing, delayed actor and targets."""

from __future__ import annotations

from collections.abc import Mapping

from torchrl.envs import EnvBase
from torchrl.objectives import TD3Loss, ValueEstimators

from nrnh_torchrl.algorithms.base import AlgorithmParts
from nrnh_torchrl.algorithms.exploration import deterministic_policy_parts
from nrnh_torchrl.algorithms.fast_losses import td3_losses
from nrnh_torchrl.algorithms.registry import ALGORITHMS
from nrnh_torchrl.models.actor_critic import deterministic_actor, materialize, q_critic


@ALGORITHMS.register("td3")
def build_td3(cfg: Mapping, env: EnvBase) -> AlgorithmParts:
    actor = deterministic_actor(env.action_spec, cfg["hidden_sizes"])
    critic = q_critic(cfg["hidden_sizes"], bool(cfg.get("critic_layer_norm", False)))
    materialize(env.fake_tensordict(), actor, critic)
    loss = TD3Loss(
        actor,
        critic,
        action_spec=env.action_spec,
        num_qvalue_nets=int(cfg.get("num_qvalue_nets", 2)),
        policy_noise=float(cfg["policy_noise"]),
        noise_clip=float(cfg["noise_clip"]),
        loss_function=cfg.get("loss_function", "l2"),
        deactivate_vmap=True,
    )
    loss.make_value_estimator(ValueEstimators.TD0, gamma=float(cfg["gamma"]))
    critic_params = loss.qvalue_network_params.values(True, True)
    return deterministic_policy_parts(cfg, env, actor, loss, critic_params, "loss_qvalue", int(cfg["policy_delay"]),
                                      fast_losses=td3_losses(loss))


build_td3.action_spaces = ("continuous",)
