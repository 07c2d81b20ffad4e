"""Critic-guided action selection at evaluation: the candidate action the twin critics value most.

Why: SAC's actor is one squashed Gaussian per state. Where two ways round a box are about equally good its mean
can settle between them, in front of the box (the stage-1 freezes, README), although the critics may already
rank a detour above standing still. Here the deterministic action is replaced by the best of the mean and
``candidates`` − 1 fixed perturbations of it, ``loc + spread · scale · ε_k``, ranked by min(Q1, Q2). The ε_k are
drawn once from ``seed``, so the policy stays a deterministic function of the observation: results do not
depend on workers or episode order, nor on batching beyond the float rounding of batched matrix products
(which can flip a near tie, as it can move the plain policy's action in the last digit). ``kind: mean`` (the
default) is the plain deterministic policy. Not in the thesis; the critic must then run on the robot too.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields

import torch
from tensordict import TensorDict, TensorDictBase
from tensordict.nn import TensorDictModuleBase
from torchrl.objectives import SACLoss

from nrnh_torchrl.algorithms.base import AlgorithmParts
from nrnh_torchrl.core.errors import ConfigError, known_keys
from nrnh_torchrl.models.actor_critic import ACTION, OBS

KINDS = ("mean", "critic")


@dataclass(frozen=True)
class ActionSelection:
    """evaluate.py's ``action_selection``: how the evaluation policy picks its action."""

    kind: str = "mean"
    candidates: int = 16
    spread: float = 1.0
    seed: int = 0

    @classmethod
    def from_cfg(cls, cfg: Mapping | None) -> ActionSelection:
        """Validate ``action_selection.*``; None gives the plain deterministic policy."""
        out = cls(**known_keys("action_selection", cfg, [f.name for f in fields(cls)]))
        if out.kind not in KINDS:
            raise ConfigError(f"action_selection.kind={out.kind!r} is invalid; allowed: {', '.join(KINDS)}")
        if isinstance(out.candidates, bool) or not isinstance(out.candidates, int) or out.candidates < 1:
            raise ConfigError(f"action_selection.candidates={out.candidates!r} is invalid; allowed: an integer >= 1")
        if isinstance(out.spread, bool) or not isinstance(out.spread, int | float) or not out.spread > 0:
            raise ConfigError(f"action_selection.spread={out.spread!r} is invalid; allowed: a number > 0")
        if isinstance(out.seed, bool) or not isinstance(out.seed, int):
            raise ConfigError(f"action_selection.seed={out.seed!r} is invalid; allowed: an integer")
        return out


MEAN = ActionSelection()


class CriticGuidedPolicy(TensorDictModuleBase):
    """observation -> the candidate action with the highest min over the loss's Q networks (SAC only)."""

    in_keys = [OBS]
    out_keys = [ACTION]

    def __init__(self, parts: AlgorithmParts, selection: ActionSelection) -> None:
        super().__init__()
        loss = parts.loss
        if not isinstance(loss, SACLoss):
            raise ConfigError(f"action_selection.kind=critic needs a SAC checkpoint (a squashed Gaussian actor "
                              f"and twin critics); this one has {type(loss).__name__}")
        self.params_net, self.squash = parts.eval_policy.module[0], parts.eval_policy.module[1]
        self.qvalue, self.q_params = loss.qvalue_network, loss.qvalue_network_params
        self.selection = selection
        self.eps: torch.Tensor | None = None

    def offsets(self, dim: int) -> torch.Tensor:
        """[candidates, dim] fixed offsets in units of the actor's scale; row 0 is zero (the mean itself)."""
        if self.eps is None or self.eps.shape[-1] != dim:
            gen = torch.Generator().manual_seed(int(self.selection.seed))
            eps = torch.randn(self.selection.candidates - 1, dim, generator=gen) * float(self.selection.spread)
            self.eps = torch.cat([torch.zeros(1, dim), eps])
        return self.eps

    def candidate_values(self, obs: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        """min_i Q_i(obs, a) for actions of shape [K, *batch, dim] -> [K, *batch]."""
        k = actions.shape[0]
        td = TensorDict({OBS: obs.expand(k, *obs.shape), ACTION: actions}, batch_size=actions.shape[:-1])
        values = []
        for i in range(self.q_params.shape[0]):
            with self.q_params[i].to_module(self.qvalue):
                values.append(self.qvalue(td.clone(False))["state_action_value"].squeeze(-1))
        return torch.stack(values).amin(0)

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        obs = tensordict.get(OBS)
        params = self.params_net(TensorDict({OBS: obs}, batch_size=obs.shape[:-1]))
        loc, scale = params.get("loc"), params.get("scale")
        eps = self.offsets(loc.shape[-1])
        perturbed = loc.unsqueeze(0) + scale.unsqueeze(0) * eps.reshape(eps.shape[0], *[1] * (loc.dim() - 1), -1)
        actions = self.squash(TensorDict({"loc": perturbed}, batch_size=perturbed.shape[:-1])).get(ACTION)
        best = self.candidate_values(obs, actions).argmax(0)
        index = best.reshape(1, *best.shape, 1).expand(1, *actions.shape[1:])
        tensordict.set(ACTION, actions.gather(0, index).squeeze(0))
        return tensordict


def selection_policy(parts: AlgorithmParts, selection: ActionSelection) -> TensorDictModuleBase:
    """The evaluation policy ``selection`` asks for: the algorithm's own, or critic-guided."""
    return parts.eval_policy if selection.kind == "mean" else CriticGuidedPolicy(parts, selection)
