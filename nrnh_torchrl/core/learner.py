"""One gradient update of any algorithm described by :class:`AlgorithmParts`.

The loss module (or the algorithm's tensor-level ``fast_losses``, same maths without TensorDict bookkeeping)
computes the loss entries; each optimiser group steps on its own entries at its own rate (TD3's policy delay),
and the target networks follow with a soft update.
"""

from __future__ import annotations

import torch
from tensordict import TensorDictBase

from nrnh_torchrl.algorithms.base import AlgorithmParts


class Learner:
    """Applies updates and keeps the update counter (which drives the delays)."""

    def __init__(self, parts: AlgorithmParts) -> None:
        self.parts = parts
        self.updates = 0
        # latest value of every scalar loss entry; the fast path skips entries whose group is not due (TD3's
        # delayed actor), so reports carry their last computed value instead of dropping the key
        self._latest: dict[str, torch.Tensor] = {}

    def update(self, batch: TensorDictBase, report: bool = True) -> dict[str, float]:
        """One gradient step; ``report=False`` skips turning the loss entries into floats (nothing is logged)."""
        parts = self.parts
        self.updates += 1
        due = [g for g in parts.groups.values() if self.updates % g.every == 0]
        if parts.fast_losses is not None:
            losses = parts.fast_losses(batch, {k for g in due for k in g.loss_keys})
        else:
            losses = parts.loss(batch)
        total = sum(losses[k] for g in due for k in g.loss_keys)
        for g in due:
            g.optimizer.zero_grad(set_to_none=True)
        total.backward()
        for g in due:
            g.optimizer.step()
        if parts.target_updater is not None and self.updates % parts.target_every == 0:
            parts.target_updater.step()
        self._latest.update((k, v.detach()) for k, v in losses.items() if v.numel() == 1)
        return {k: float(v) for k, v in self._latest.items()} if report else {}

    def state_dict(self) -> dict:
        return {
            "loss": self.parts.loss.state_dict(),
            "optimizers": {name: g.optimizer.state_dict() for name, g in self.parts.groups.items()},
            "updates": self.updates,
        }

    def load_state_dict(self, state: dict) -> None:
        """Load weights, optimiser moments and the update count. A state saved to act only (a zoo agent that no
        suite fine-tunes) has no ``optimizers``: the optimisers then start fresh."""
        self.parts.loss.load_state_dict(state["loss"])
        for name, g in self.parts.groups.items():
            if "optimizers" in state:
                g.optimizer.load_state_dict(state["optimizers"][name])
        self.updates = int(state["updates"])


def set_threads(threads: int | str) -> int:
    """Set torch's intra-op threads; "auto" = 1 learner thread, leaving the other core to the simulator."""
    n = 1 if threads == "auto" else int(threads)
    torch.set_num_threads(n)
    return n
