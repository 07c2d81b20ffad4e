"""NRNH-AR's own DRL phase loss (paper §2.5, eq. 12): USL's networks with the reward of eq. 11."""

from __future__ import annotations

from nrnh_torchrl.nrnh.losses.twin_td import TwinTDLoss


class NRNHDRLLoss(TwinTDLoss):
    """Eq. 12: L_critic = 1/N Σ (Q_p − (r + γQ_r))²; L_actor = −Q_p; eqs. 8–9 soft updates.

    Unlike USL the critic by default scores the action taken (``critic_action="taken"``): r is the reward of that
    action, so only then is r + γQ_r its Bellman target (the paper's Q_p = π_ϕ(C_c, a_p) is the other setting).
    """

    uses_reward = True

    def __init__(self, *args: object, critic_action: str = "taken", **kwargs: object) -> None:
        super().__init__(*args, critic_action=critic_action, **kwargs)
