"""What the three NRNH-AR losses share: the predicted/real network pairs, frozen evaluation and eq. 3's update.

The paper's *predicted* networks are the trained ones; its *real* networks are TorchRL's target networks under
another name, except that they have their own roles (USL's real actor starts random; SSL has a real critic but no
real actor). They are therefore ordinary sub-modules here, updated only by :meth:`TwinLossBase.soft_update`
(eqs. 3, 8, 9: real ← τ·predicted + (1 − τ)·real) and never by a gradient.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

import torch
from tensordict import TensorDict, TensorDictBase
from tensordict.nn import TensorDictModuleBase
from tensordict.utils import NestedKey
from torch import nn
from torchrl.objectives import LossModule

CRITIC_ACTIONS = ("predicted", "taken")


def soft_update_(target: nn.Module, source: nn.Module, tau: float) -> None:
    """target ← τ·source + (1 − τ)·target, parameter by parameter (eqs. 3, 8, 9)."""
    with torch.no_grad():
        TensorDict.from_module(target).lerp_(TensorDict.from_module(source), float(tau))


def freeze_(module: nn.Module) -> nn.Module:
    """A real network: no gradients ever reach it."""
    for p in module.parameters():
        p.requires_grad_(False)
    return module


@contextmanager
def detached(module: nn.Module) -> Iterator[nn.Module]:
    """Run ``module`` with its parameters detached, so a loss through it trains only what feeds it."""
    params = TensorDict.from_module(module)
    with params.detach().to_module(module):
        yield module


class TwinLossBase(LossModule):
    """Keys, τ and the soft update shared by :class:`SSLLoss`, :class:`USLLoss` and :class:`NRNHDRLLoss`.

    Networks are TensorDict modules: the actor reads ``observation`` and writes ``action``; a critic reads
    ``observation`` and ``action`` and writes ``state_action_value`` (the shapes :mod:`nrnh_torchrl.models`
    builds, so the weights hand over to the stock TD3 / DDPG losses unchanged).
    """

    @dataclass
    class _AcceptedKeys:
        observation: NestedKey = "observation"
        action: NestedKey = "action"
        state_action_value: NestedKey = "state_action_value"
        reward: NestedKey = "reward"
        done: NestedKey = "done"
        terminated: NestedKey = "terminated"

    default_keys = _AcceptedKeys
    default_value_estimator = None
    # (real, predicted) attribute pairs that soft_update ties together
    _pairs: tuple[tuple[str, str], ...] = ()

    def __init__(self, tau: float, imitation_weight: float = 0.0) -> None:
        super().__init__()
        if not 0.0 < float(tau) <= 1.0:
            raise ValueError(f"tau={tau!r} is invalid; allowed: a number in (0, 1]")
        if not float(imitation_weight) >= 0.0:
            raise ValueError(f"imitation_weight={imitation_weight!r} is invalid; allowed: a number >= 0")
        self.tau = float(tau)
        self.imitation_weight = float(imitation_weight)

    def _actor_loss(self, q_actor: torch.Tensor, a_pred: torch.Tensor,
                    a_ref: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """−mean Q_p (eqs. 2, 7, 12) plus ``imitation_weight`` × mean (a_p − a_ref)²; returns (loss, imitation).

        The imitation term is our addition (0 = the paper's equations): without reward the critics cannot rank
        actions, so climbing Q_p alone moves the actor anywhere; the term keeps it near the replayed actions,
        the labelled safe actions of SSL (as TD3+BC does for offline RL).
        """
        imitation = ((a_pred - a_ref) ** 2).mean()
        return -q_actor.mean() + self.imitation_weight * imitation, imitation.detach()

    def soft_update(self) -> None:
        """Move every real network towards its predicted twin (called after the optimiser steps)."""
        for real, predicted in self._pairs:
            soft_update_(getattr(self, real), getattr(self, predicted), self.tau)

    def step(self) -> None:
        """Alias of :meth:`soft_update`, so the loss is its own target updater (``SoftUpdate.step``'s name)."""
        self.soft_update()

    def _action(self, actor: TensorDictModuleBase, obs: torch.Tensor) -> torch.Tensor:
        k = self.tensor_keys
        return actor(TensorDict({k.observation: obs}, batch_size=obs.shape[:-1])).get(k.action)

    def _q(self, critic: TensorDictModuleBase, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        k = self.tensor_keys
        td = TensorDict({k.observation: obs, k.action: action}, batch_size=obs.shape[:-1])
        return critic(td).get(k.state_action_value).squeeze(-1)

    def _next(self, td: TensorDictBase, key: NestedKey) -> torch.Tensor:
        return td.get(("next", key) if isinstance(key, str) else ("next", *key))

    @staticmethod
    def _check_choice(name: str, value: str) -> str:
        if value not in CRITIC_ACTIONS:
            raise ValueError(f"{name}={value!r} is invalid; allowed: {', '.join(CRITIC_ACTIONS)}")
        return value


def action_bins(action: torch.Tensor, n: int) -> torch.Tensor:
    """Macro-action index of a continuous action in [-1, 1] cut into ``n`` equal bins (as the car env does)."""
    return torch.clamp(torch.floor((action.reshape(action.shape[0], -1)[:, 0] + 1.0) * 0.5 * n), 0, n - 1).long()
