"""Exploration wrappers for deterministic actors."""

from __future__ import annotations

from collections.abc import Mapping

from tensordict.nn import TensorDictModuleBase, TensorDictSequential
from torchrl.data import TensorSpec
from torchrl.envs import EnvBase
from torchrl.modules import AdditiveGaussianModule
from torchrl.objectives import LossModule

from nrnh_torchrl.algorithms.base import AlgorithmParts, FastSoftUpdate, OptimGroup, adam
from nrnh_torchrl.algorithms.fast_losses import LossFn


def gaussian_exploration(actor: TensorDictModuleBase, spec: TensorSpec, sigma: float) -> TensorDictSequential:
    """Actor + constant-σ Gaussian action noise, clipped to the action bounds (thesis §3.1.3: σ = 0.1)."""
    noise = AdditiveGaussianModule(spec=spec, sigma_init=float(sigma), sigma_end=float(sigma), annealing_num_steps=1)
    return TensorDictSequential(actor, noise)


def deterministic_policy_parts(
    cfg: Mapping,
    env: EnvBase,
    actor: TensorDictModuleBase,
    loss: LossModule,
    critic_params: object,
    critic_loss_key: str,
    delay: int = 1,
    fast_losses: LossFn | None = None,
) -> AlgorithmParts:
    """Parts shared by DDPG and TD3: Gaussian exploration, actor and critic Adam groups, soft targets.

    ``delay`` > 1 is TD3's policy delay: the actor and the target networks step once every ``delay`` updates.
    """
    groups = {
        "critic": OptimGroup(adam(critic_params, cfg["critic_lr"]), (critic_loss_key,)),
        "actor": OptimGroup(adam(loss.actor_network_params.values(True, True), cfg["actor_lr"]), ("loss_actor",),
                            every=delay),
    }
    return AlgorithmParts(
        loss=loss,
        explore_policy=gaussian_exploration(actor, env.action_spec, cfg["exploration_sigma"]),
        eval_policy=actor,
        groups=groups,
        target_updater=FastSoftUpdate(loss, tau=float(cfg["tau"])),
        target_every=delay,
        fast_losses=fast_losses if cfg.get("fast_losses", False) else None,
        n_step_targets=True,  # torchrl's TD(0) estimator and the fast losses discount by γ^steps_to_next_obs
    )
