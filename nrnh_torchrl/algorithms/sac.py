"""SAC with torchrl's stock ``SACLoss`` (auto entropy, twin Q, TD(0) targets)."""

from __future__ import annotations

from collections.abc import Mapping

from torchrl.envs import EnvBase
from torchrl.objectives import SACLoss, ValueEstimators

from nrnh_torchrl.algorithms.base import AlgorithmParts, FastSoftUpdate, OptimGroup, adam
from nrnh_torchrl.algorithms.fast_losses import sac_losses
from nrnh_torchrl.algorithms.registry import ALGORITHMS
from nrnh_torchrl.models.actor_critic import materialize, q_critic, tanh_gaussian_actor, tanh_gaussian_mode


@ALGORITHMS.register("sac")
def build_sac(cfg: Mapping, env: EnvBase) -> AlgorithmParts:
    actor = tanh_gaussian_actor(env.action_spec, cfg["hidden_sizes"])
    critic = q_critic(cfg["hidden_sizes"], bool(cfg.get("critic_layer_norm", False)))
    materialize(env.fake_tensordict(), actor, critic)
    target_entropy = cfg.get("target_entropy", "auto")
    loss = SACLoss(
        actor,
        critic,
        num_qvalue_nets=int(cfg.get("num_qvalue_nets", 2)),
        loss_function=cfg.get("loss_function", "l2"),
        alpha_init=float(cfg.get("alpha_init", 1.0)),
        target_entropy=target_entropy if target_entropy == "auto" else float(target_entropy),
        action_spec=env.action_spec,
        deactivate_vmap=True,  # a plain loop over the Q nets is faster than vmap on CPU
    )
    loss.make_value_estimator(ValueEstimators.TD0, gamma=float(cfg["gamma"]))
    groups = {
        "actor": OptimGroup(adam(loss.actor_network_params.values(True, True), cfg["actor_lr"]), ("loss_actor",)),
        "critic": OptimGroup(adam(loss.qvalue_network_params.values(True, True), cfg["critic_lr"]), ("loss_qvalue",)),
        "alpha": OptimGroup(adam([loss.log_alpha], cfg["alpha_lr"]), ("loss_alpha",)),
    }
    return AlgorithmParts(
        loss=loss,
        explore_policy=actor,
        eval_policy=tanh_gaussian_mode(actor, env.action_spec),
        groups=groups,
        target_updater=FastSoftUpdate(loss, tau=float(cfg["tau"])),
        fast_losses=sac_losses(loss) if cfg.get("fast_losses", False) else None,
        n_step_targets=True,  # torchrl's TD(0) estimator and the fast losses discount by γ^steps_to_next_obs
    )


build_sac.action_spaces = ("continuous",)
