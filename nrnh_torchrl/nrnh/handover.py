"""Hand the tri-fold networks from one phase to the next, or to a stock TorchRL loss (the "-m" variants).

The pre-trained networks (:class:`TwinNets`) are built by the same builders as TD3 / DDPG's, so their layers line
up; weights are copied Linear layer by Linear layer in order. A layer with more outputs than its source (SAC's
actor also outputs a scale) gets the source's rows and keeps its own fresh ones for the rest.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from dataclasses import dataclass

import torch
from tensordict import TensorDict
from tensordict.nn import TensorDictModuleBase
from torch import nn
from torchrl.data import TensorSpec
from torchrl.objectives import LossModule

from nrnh_torchrl.models.actor_critic import deterministic_actor, materialize, q_critic

NAMES = ("actor", "critic", "real_actor", "real_critic")
# stock-loss parameter sets that take pre-trained weights: (attribute, source networks for its copies)
STOCK_TARGETS = (
    ("actor_network_params", ("actor",)),
    ("qvalue_network_params", ("critic", "real_critic")),
    ("value_network_params", ("critic",)),
)


@dataclass
class TwinNets:
    """The four networks of the tri-fold phases; ``real_*`` are only ever soft-updated."""

    actor: TensorDictModuleBase
    critic: TensorDictModuleBase
    real_actor: TensorDictModuleBase
    real_critic: TensorDictModuleBase

    def modules(self) -> dict[str, nn.Module]:
        return {n: getattr(self, n) for n in NAMES}

    def state_dict(self) -> dict[str, dict]:
        return {n: m.state_dict() for n, m in self.modules().items()}

    def load_state_dict(self, state: Mapping[str, Mapping]) -> None:
        missing = [n for n in NAMES if n not in state]
        if missing:
            raise ValueError(f"tri-fold weights lack {missing}; expected {list(NAMES)}")
        for n, m in self.modules().items():
            m.load_state_dict(state[n])


def build_twin_nets(action_spec: TensorSpec, hidden_sizes: list[int], example_td: object) -> TwinNets:
    """Actor μ (tanh into the action bounds) and critic π(s, a), each with a real twin starting as a copy."""
    actor, critic = deterministic_actor(action_spec, hidden_sizes), q_critic(hidden_sizes)
    materialize(example_td, actor, critic)
    return TwinNets(actor, critic, copy.deepcopy(actor), copy.deepcopy(critic))


def reinit_(module: nn.Module) -> None:
    """Fresh random weights (the USL real actor "initialized randomly")."""
    for m in module.modules():
        if isinstance(m, nn.Linear):
            m.reset_parameters()


def _linear_pairs(params: TensorDict) -> list[tuple[str, str]]:
    """(weight key, bias key) of each Linear layer, in order, from a parameter TensorDict."""
    keys = list(params.keys(True, True))
    weights = [k for k in keys if (k[-1] if isinstance(k, tuple) else k).endswith("weight")]
    return [(w, (w[:-1] + ("bias",)) if isinstance(w, tuple) else w[: -len("weight")] + "bias") for w in weights]


def _copy_layers_(dst: TensorDict, src: TensorDict) -> None:
    dst_pairs, src_pairs = _linear_pairs(dst), _linear_pairs(src)
    if len(dst_pairs) != len(src_pairs):
        raise ValueError(f"cannot hand over weights: {len(src_pairs)} layers pre-trained, {len(dst_pairs)} expected "
                         "(give the DRL algorithm the same hidden_sizes as the tri-fold networks)")
    with torch.no_grad():
        for (dw, db), (sw, sb) in zip(dst_pairs, src_pairs):
            d, s = dst.get(dw), src.get(sw)
            if d.shape[1:] != s.shape[1:] or d.shape[0] < s.shape[0]:
                raise ValueError(f"cannot hand over layer {sw}: shape {tuple(s.shape)} into {tuple(d.shape)}")
            d[: s.shape[0]].copy_(s)
            dst.get(db)[: s.shape[0]].copy_(src.get(sb))


def load_into_stock_(loss: LossModule, nets: TwinNets) -> list[str]:
    """Copy pre-trained weights into a stock loss's online networks, then its targets from those; returns what
    was filled. Twin Q networks (TD3, SAC) take the predicted and the real critic, so the twins start different."""
    filled = []
    for attr, sources in STOCK_TARGETS:
        params = getattr(loss, attr, None)
        if params is None:
            continue
        srcs = [TensorDict.from_module(getattr(nets, s)) for s in sources]
        if params.batch_size:  # stacked twin Q networks: [n_nets, ...] per leaf
            for i in range(params.batch_size[0]):
                _copy_layers_(params[i], srcs[i % len(srcs)])
        else:
            _copy_layers_(params, srcs[0])
        target = getattr(loss, "target_" + attr, None)
        if target is not None:
            with torch.no_grad():
                target.data.copy_(params.data)
        filled.append(attr)
    if not filled:
        raise ValueError(f"{type(loss).__name__} has no actor or critic parameters to take the pre-trained weights")
    return filled
