"""USL phase loss (paper §2.4, Fig. 5, eqs. 4–9): twin actors and critics, no reward."""

from __future__ import annotations

from nrnh_torchrl.nrnh.losses.twin_td import TwinTDLoss


class USLLoss(TwinTDLoss):
    """Eq. 6: L_critic = 1/N Σ (Q_p − γQ_r)²; eq. 7: L_actor = −Q_p; eqs. 8–9 soft updates (see :class:`TwinTDLoss`).

    The phase starts the real actor from random weights (the paper: "initialized randomly"), the other three
    networks from SSL; that is the phase's job (:mod:`nrnh_torchrl.nrnh.phases`), not the loss's.
    """

    uses_reward = False
