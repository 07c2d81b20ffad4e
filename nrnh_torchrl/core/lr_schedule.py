"""Learning rates annealed over a phase's frames (``train.lr_schedule``; not in the thesis or the paper).

At a constant rate a converged SAC policy keeps moving: on SphereNav stage 1 the last checkpoints of one run
fail mostly different episodes (README "SAC on curriculum stage 1"). Annealing every optimiser's rate towards
the end of the budget is the usual remedy. The factor is a pure function of the frame count, so a resumed run
gets the same rates without any saved state.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from nrnh_torchrl.algorithms.base import OptimGroup
from nrnh_torchrl.core.errors import ConfigError

SCHEDULES = ("constant", "linear", "cosine")


def lr_factor(kind: str, progress: float, final_fraction: float) -> float:
    """The multiplier of the base rate at ``progress`` in [0, 1] of the annealed span."""
    t = min(1.0, max(0.0, progress))
    if kind == "constant":
        return 1.0
    shape = 1.0 - t if kind == "linear" else 0.5 * (1.0 + math.cos(math.pi * t))
    return final_fraction + (1.0 - final_fraction) * shape


class LRSchedule:
    """Sets each param group's rate to its ``initial_lr`` × factor, annealed from ``start_frames`` to ``total_frames``.

    ``initial_lr`` is the rate the optimiser was built with, kept in the param group as torch's own schedulers keep
    it, so it travels in the optimiser's state dict: a resumed run, or a warm-up fine-tuning that loads an annealed
    checkpoint, still knows the configured rate. A constant schedule puts that rate back.
    """

    def __init__(self, groups: Mapping[str, OptimGroup], kind: str, final_fraction: float,
                 start_frames: int, total_frames: int) -> None:
        if kind not in SCHEDULES:
            raise ConfigError(f"train.lr_schedule={kind!r} is not known; allowed: {', '.join(SCHEDULES)}")
        if isinstance(final_fraction, bool) or not isinstance(final_fraction, int | float) \
                or not 0.0 <= final_fraction <= 1.0:
            raise ConfigError(f"train.lr_final_fraction={final_fraction!r} is invalid; expected a number in [0, 1]")
        self.kind, self.final_fraction = kind, float(final_fraction)
        self.start, self.span = int(start_frames), max(1, int(total_frames) - int(start_frames))
        # optimisers, not their param-group dicts: ``Optimizer.load_state_dict`` replaces those dicts
        self._optimizers = [g.optimizer for g in groups.values()]
        self._initial_lrs()

    def _initial_lrs(self) -> list[dict]:
        param_groups = [pg for opt in self._optimizers for pg in opt.param_groups]
        for pg in param_groups:
            pg.setdefault("initial_lr", float(pg["lr"]))
        return param_groups

    def factor(self, frames: int) -> float:
        return lr_factor(self.kind, (frames - self.start) / self.span, self.final_fraction)

    def apply(self, frames: int) -> float:
        """Set the rates for the updates that follow ``frames`` collected frames; returns the factor."""
        f = self.factor(frames)
        for pg in self._initial_lrs():
            pg["lr"] = pg["initial_lr"] * f
        return f
