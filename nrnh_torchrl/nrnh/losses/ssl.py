"""SSL phase loss (paper §2.3, Fig. 4): one actor, a predicted critic and a real critic."""

from __future__ import annotations

import torch
from tensordict import TensorDict, TensorDictBase
from tensordict.nn import TensorDictModuleBase

from nrnh_torchrl.nrnh.losses.twin import TwinLossBase, action_bins, detached, freeze_


class SSLLoss(TwinLossBase):
    """Self-supervised learning on the real actions the robot chose itself.

    With C_c the state (``observation``), a_r the action taken (``action``: drawn at random from the actions
    that avoid the collision, :mod:`nrnh_torchrl.nrnh.ssl_policy`) and a_p = μ_φ(C_c):

    - eq. 1, ``loss_critic`` = 1/N Σ (π_ϕ'(C_c, a_r) − π_ϕ(C_c, a_p))². Q_r comes from the *real* critic and a_p is
      detached, so this trains the predicted critic only.
    - eq. 2, ``loss_actor`` = −1/N Σ π_ϕ(C_c, μ_φ(C_c)), with the critic's weights detached: the actor only.
    - eq. 3, after the optimiser step: ϕ' ← τϕ + (1 − τ)ϕ' (:meth:`soft_update`), τ = 0.1 in the paper.
    - ``imitation_weight`` λ (our addition; 0 = eqs. 1–3 exactly): ``loss_actor`` += λ · 1/N Σ (a_p − a_r)².
      Why: eqs. 1–2 give the actor no signal towards a_r (eq. 2 climbs a critic that eq. 1 fits to the quality of
      a *different* action), yet §2.3 says SSL learns "from labeled examples" with "clear instructions on the
      actions it should perform" and moves on when "real and predicted actions" match. Without the term the
      SSL actor stays wherever its initial weights point (measured: 0 % success after SSL on arena (a)).

    Diagnostics: ``q_real``, ``q_predicted`` (batch means), ``quality_gap`` = mean |Q_r − Q_p| and
    ``action_agreement`` = share of the batch where a_r and a_p fall in the same of ``n_actions`` macro-action
    bins; the learning level's agreement test reads one of the two (:mod:`nrnh_torchrl.nrnh.learning_level`).
    """

    _pairs = (("real_critic", "critic"),)

    def __init__(self, actor: TensorDictModuleBase, critic: TensorDictModuleBase, real_critic: TensorDictModuleBase,
                 tau: float = 0.1, n_actions: int = 4, imitation_weight: float = 0.0) -> None:
        super().__init__(tau, imitation_weight)
        self.actor = actor
        self.critic = critic
        self.real_critic = freeze_(real_critic)
        self.n_actions = int(n_actions)

    def forward(self, tensordict: TensorDictBase) -> TensorDict:
        k = self.tensor_keys
        obs, a_real = tensordict.get(k.observation), tensordict.get(k.action)
        with torch.no_grad():
            q_real = self._q(self.real_critic, obs, a_real)
        a_pred = self._action(self.actor, obs)
        q_pred = self._q(self.critic, obs, a_pred.detach())
        with detached(self.critic):
            q_actor = self._q(self.critic, obs, a_pred)
        agree = (action_bins(a_real, self.n_actions) == action_bins(a_pred.detach(), self.n_actions)).float()
        loss_actor, imitation = self._actor_loss(q_actor, a_pred, a_real)
        return TensorDict({
            "loss_critic": ((q_real - q_pred) ** 2).mean(),
            "loss_actor": loss_actor,
            "imitation": imitation,
            "q_real": q_real.mean(),
            "q_predicted": q_pred.detach().mean(),
            "quality_gap": (q_real - q_pred.detach()).abs().mean(),
            "action_agreement": agree.mean(),
        }, batch_size=[])
