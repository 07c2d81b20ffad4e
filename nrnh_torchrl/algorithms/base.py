"""What an algorithm builder hands to the training loop."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModuleBase
from torchrl.objectives import LossModule, SoftUpdate


@dataclass
class OptimGroup:
    """An optimiser, the loss entries it minimises, and how often it steps (TD3's policy delay)."""

    optimizer: torch.optim.Optimizer
    loss_keys: tuple[str, ...]
    every: int = 1


@dataclass
class AlgorithmParts:
    """Everything the loop needs; the loop itself is algorithm-agnostic."""

    loss: LossModule
    explore_policy: TensorDictModuleBase
    eval_policy: TensorDictModuleBase
    groups: dict[str, OptimGroup]
    target_updater: SoftUpdate | None
    target_every: int = 1
    action_space: str = "continuous"
    # called once per collected batch with the frame count (e.g. to anneal epsilon)
    on_batch: Callable[[int], None] | None = None
    # turns a collected batch into what is stored (e.g. Deep SARSA attaching the next action taken);
    # may return fewer rows; stateful across batches if it needs to be
    batch_postproc: Callable[[TensorDictBase], TensorDictBase] | None = None
    # extra keys to keep in the replay buffer besides observation/action/next reward, done, terminated
    extra_replay_keys: tuple = ()
    # modules whose state a checkpoint must carry besides the loss (e.g. an annealed exploration module)
    extra_modules: dict = field(default_factory=dict)


def adam(params: object, lr: float) -> torch.optim.Adam:
    """Adam; foreach kernels are the fastest choice on CPU here."""
    return torch.optim.Adam(params, lr=float(lr), foreach=True)
