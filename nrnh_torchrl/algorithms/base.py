"""What an algorithm builder hands to the training loop."""

from __future__ import annotations

from collections.abc import Callable, Collection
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
    # (batch, due loss keys) -> loss entries: the same maths as ``loss`` on plain tensors, computing only the
    # entries whose group steps this update (algorithms/fast_losses.py); None = call ``loss`` itself
    fast_losses: Callable[[TensorDictBase, Collection[str]], dict[str, torch.Tensor]] | None = None
    # True when the TD target discounts by γ^steps_to_next_obs, so ``algo.n_step`` > 1 may fill the replay
    n_step_targets: bool = False


def adam(params: object, lr: float) -> torch.optim.Adam:
    """Adam with the fused kernel (faster per step than foreach on CPU; see benchmarks/update_throughput.py)."""
    return torch.optim.Adam(params, lr=float(lr), fused=True)


class FastSoftUpdate(SoftUpdate):
    """torchrl's SoftUpdate as one ``_foreach_lerp_`` over cached tensor lists (same maths, less bookkeeping).

    The lists hold the loss module's own parameter and target tensors; loading a checkpoint copies into those
    tensors in place, so the cache stays valid.
    """

    _pairs: tuple[list[torch.Tensor], list[torch.Tensor]] | None = None

    @torch.no_grad()
    def step(self) -> None:
        if self._pairs is None:
            if not self.initialized:
                raise RuntimeError("FastSoftUpdate must be initialized before step()")
            sources, targets = [], []
            for key, params in self._sources.items():
                target = self._targets.get(f"target_{key}")
                for leaf in params.keys(True, True):
                    sources.append(params.get(leaf).data)
                    targets.append(target.get(leaf).data)
            self._pairs = (targets, sources)
        torch._foreach_lerp_(*self._pairs, 1 - self.eps)
