"""The stage gate of thesis §3.4.4: advance only when performance and its stability both meet the bar.

Decision rule, evaluated after every gate evaluation of a stage (documented choice; the thesis names
the criteria but not their exact form):

- ``hold`` until the stage has used its minimum budget and at least ``window`` evaluations exist;
- ``advance`` when the latest evaluation has SR >= ``success_rate`` and CR <= ``collision_rate``, and over the
  last ``window`` evaluations std(SR) <= ``max_success_std`` and std(return) <= ``max_return_cv`` x |mean return|;
- ``budget`` when the maximum budget is used up without passing (the stage ends; ``on_budget`` says whether the
  curriculum then advances or stops);
- otherwise ``hold``.
"""

from __future__ import annotations

import statistics
from collections.abc import Mapping, Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class GateDecision:
    decision: str  # advance | hold | budget
    reason: str


@dataclass(frozen=True)
class Gate:
    success_rate: float = 0.75
    collision_rate: float = 0.15
    window: int = 3
    max_success_std: float = 0.05
    max_return_cv: float = 0.25

    @classmethod
    def from_cfg(cls, cfg: Mapping) -> Gate:
        keys = ("success_rate", "collision_rate", "window", "max_success_std", "max_return_cv")
        return cls(**{k: cfg[k] for k in keys if k in cfg})

    def decide(self, history: Sequence[Mapping], frames: int, min_frames: int, max_frames: int) -> GateDecision:
        """Decide from a stage's evaluation history (each with success_rate, collision_rate, mean_return)."""
        passed, why = self._passes(history)
        if frames < min_frames:
            return GateDecision("hold", f"minimum budget not used ({frames} < {min_frames} frames); {why}")
        if passed:
            return GateDecision("advance", why)
        if frames >= max_frames:
            return GateDecision("budget", f"maximum budget used ({frames} >= {max_frames} frames); {why}")
        return GateDecision("hold", why)

    def _passes(self, history: Sequence[Mapping]) -> tuple[bool, str]:
        if not history:
            return False, "no evaluation yet"
        last = history[-1]
        sr, cr = float(last["success_rate"]), float(last["collision_rate"])
        if sr < self.success_rate:
            return False, f"SR {sr:.2f} < {self.success_rate}"
        if cr > self.collision_rate:
            return False, f"CR {cr:.2f} > {self.collision_rate}"
        if len(history) < self.window:
            return False, f"only {len(history)} of {self.window} evaluations for the stability window"
        recent = history[-self.window :]
        sr_std = statistics.pstdev(float(h["success_rate"]) for h in recent)
        rets = [float(h["mean_return"]) for h in recent]
        ret_std, ret_mean = statistics.pstdev(rets), statistics.fmean(rets)
        if sr_std > self.max_success_std:
            return False, f"SR std {sr_std:.3f} > {self.max_success_std} over {self.window} evaluations"
        if ret_std > self.max_return_cv * abs(ret_mean):
            return False, f"return std {ret_std:.1f} > {self.max_return_cv} x |mean {ret_mean:.1f}|"
        return True, f"SR {sr:.2f}, CR {cr:.2f}, SR std {sr_std:.3f}, return std {ret_std:.1f} (stable)"
