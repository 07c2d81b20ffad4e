"""The twin actor-critic loss of USL (eqs. 4–9) and DRL (eq. 12): the same networks, with or without reward."""

from __future__ import annotations

import torch
from tensordict import TensorDict, TensorDictBase
from tensordict.nn import TensorDictModuleBase

from nrnh_torchrl.nrnh.losses.twin import TwinLossBase, detached, freeze_


class TwinTDLoss(TwinLossBase):
    """Predicted and real actors and critics; the real pair gives the bootstrap value of the next state.

    a_r = μ_φ'(C̃_c) and Q_r = π_ϕ'(C̃_c, a_r) on the next state C̃_c (eq. 4); Q_p = π_ϕ(C_c, a) on the state,
    with a = a_p = μ_φ(C_c) (eq. 5, ``critic_action="predicted"``) or the action the robot took
    (``critic_action="taken"``, the action whose reward is r). The critic loss is 1/N Σ (Q_p − (s·r + γQ_r))²,
    s = 0 in USL (eq. 6) and 1 in DRL (eq. 12); a_p is detached there, so it trains the predicted critic only.
    ``loss_actor`` = −1/N Σ π_ϕ(C_c, μ_φ(C_c)) with the critic's weights detached (eq. 7): the actor only.
    After the optimiser steps, :meth:`soft_update` applies eqs. 8–9 to both pairs.

    ``mask_terminal`` (not in the paper's equations): a transition that ends the episode (target seen) has no
    next state, so its bootstrap term γQ_r is dropped; ``false`` keeps the equations literally.
    ``imitation_weight`` (not in the paper; 0 = eqs. 7 and 12 as printed) adds λ · (a_p − a)² on the replayed
    action a to the actor loss (:meth:`TwinLossBase._actor_loss`).
    """

    _pairs = (("real_critic", "critic"), ("real_actor", "actor"))
    uses_reward = False

    def __init__(self, actor: TensorDictModuleBase, critic: TensorDictModuleBase, real_actor: TensorDictModuleBase,
                 real_critic: TensorDictModuleBase, gamma: float = 0.9, tau: float = 0.1,
                 critic_action: str = "predicted", mask_terminal: bool = True,
                 imitation_weight: float = 0.0) -> None:
        super().__init__(tau, imitation_weight)
        if not 0.0 <= float(gamma) <= 1.0:
            raise ValueError(f"gamma={gamma!r} is invalid; allowed: a number in [0, 1]")
        self.actor = actor
        self.critic = critic
        self.real_actor = freeze_(real_actor)
        self.real_critic = freeze_(real_critic)
        self.gamma = float(gamma)
        self.critic_action = self._check_choice("critic_action", critic_action)
        self.mask_terminal = bool(mask_terminal)

    def forward(self, tensordict: TensorDictBase) -> TensorDict:
        k = self.tensor_keys
        obs, next_obs = tensordict.get(k.observation), self._next(tensordict, k.observation)
        with torch.no_grad():
            q_real = self._q(self.real_critic, next_obs, self._action(self.real_actor, next_obs))
            bootstrap = self.gamma * q_real
            if self.mask_terminal:
                bootstrap = bootstrap * (~self._next(tensordict, k.terminated).reshape(q_real.shape)).float()
            target = bootstrap
            if self.uses_reward:
                target = self._next(tensordict, k.reward).reshape(q_real.shape) + bootstrap
        a_pred = self._action(self.actor, obs)
        a_taken = tensordict.get(k.action)
        q_pred = self._q(self.critic, obs, a_pred.detach() if self.critic_action == "predicted" else a_taken)
        with detached(self.critic):
            q_actor = self._q(self.critic, obs, a_pred)
        loss_actor, imitation = self._actor_loss(q_actor, a_pred, a_taken)
        return TensorDict({
            "loss_critic": ((q_pred - target) ** 2).mean(),
            "loss_actor": loss_actor,
            "imitation": imitation,
            "q_real": q_real.mean(),
            "q_predicted": q_pred.detach().mean(),
            "td_error": (q_pred.detach() - target).abs().mean(),
        }, batch_size=[])
