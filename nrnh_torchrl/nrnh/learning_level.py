"""Learning level A and the T-consecutive-iterations rule that ends a phase (paper §2.3–2.4, eq. 10).

Two rules, one per kind of phase:

- ``step`` (SSL): A starts at 0 and moves by ±``step`` (0.1) per iteration — up when the real and predicted
  quality agree, down otherwise — clipped to [0, 1]. The agreement test is the phase's choice
  (:func:`agreement`): ``quality`` = |Q_r − Q_p| ≤ ``tolerance`` (default), or ``action`` = a_r and a_p pick the
  same macro action (the paper's wording "matching real and predicted actions").
- ``loss`` (USL, DRL): A = 1 − L_critic (eq. 10), clipped to [0, ``cap``]; ``cap`` < 1 because a critic loss of
  exactly 0 would mean overfitting (the paper: the highest A is in [0.990, 1)).

A is "at its top" when A ≥ ``top`` (1.0 for ``step``, 0.99 for ``loss``); the phase may end once A has been at
its top for ``T`` consecutive iterations (T = 10). :meth:`LearningLevel.held` says so; the first iteration at
which that happened is kept as ``converged_at`` even when the phase trains on to its budget.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Mapping
from dataclasses import dataclass, field

RULES = ("step", "loss")
AGREEMENT_TESTS = ("quality", "action")


def agreement(diagnostics: Mapping[str, float], test: str, tolerance: float, action_fraction: float = 1.0) -> bool:
    """SSL's agreement of real and predicted quality (``quality``) or action (``action``: at least
    ``action_fraction`` of the batch picks the same macro action, 1.0 = every sample) in one update."""
    if test == "quality":
        return float(diagnostics["quality_gap"]) <= tolerance
    if test == "action":
        if not 0.0 < action_fraction <= 1.0:
            raise ValueError(f"action_fraction={action_fraction!r} is invalid; allowed: a number in (0, 1]")
        return float(diagnostics["action_agreement"]) >= action_fraction - 1e-9
    raise ValueError(f"agreement={test!r} is invalid; allowed: {', '.join(AGREEMENT_TESTS)}")


@dataclass
class LearningLevel:
    """A, its history and the T gate; see the module docstring for the two rules."""

    rule: str = "step"
    step: float = 0.1
    cap: float = 0.999
    top: float = 1.0
    T: int = 10
    value: float = 0.0
    run: int = 0
    iterations: int = 0
    converged_at: int | None = None
    history: list[float] = field(default_factory=list)

    def __post_init__(self) -> None:
        if self.rule not in RULES:
            raise ValueError(f"learning level rule={self.rule!r} is invalid; allowed: {', '.join(RULES)}")
        if self.T < 1:
            raise ValueError(f"learning level T={self.T!r} is invalid; allowed: an integer >= 1")
        hi = 1.0 if self.rule == "step" else self.cap
        if not 0.0 < self.top <= hi:
            raise ValueError(f"learning level top={self.top!r} is invalid; allowed: a number in (0, {hi}]")

    def update(self, *, agree: bool | None = None, critic_loss: float | None = None) -> float:
        """One iteration: ``agree`` for the ``step`` rule, ``critic_loss`` for the ``loss`` rule; returns A."""
        if self.rule == "step":
            if agree is None:
                raise ValueError("the step rule needs agree=True/False")
            self.value = min(1.0, max(0.0, self.value + (self.step if agree else -self.step)))
            self.value = round(self.value, 10)  # 0.1 steps: keep 1.0 exactly reachable
        else:
            if critic_loss is None or not math.isfinite(critic_loss):
                raise ValueError(f"the loss rule needs a finite critic_loss, got {critic_loss!r}")
            self.value = min(self.cap, max(0.0, 1.0 - float(critic_loss)))
        self.iterations += 1
        self.history.append(self.value)
        self.run = self.run + 1 if self.value >= self.top - 1e-9 else 0
        if self.held and self.converged_at is None:
            self.converged_at = self.iterations
        return self.value

    @property
    def held(self) -> bool:
        """A has been at its top for T consecutive iterations."""
        return self.run >= self.T

    @property
    def oscillation(self) -> float:
        """σ(A) over the phase (Table 4's "learning oscillation"); 0 with fewer than two iterations."""
        return statistics.pstdev(self.history) if len(self.history) > 1 else 0.0

    def state_dict(self) -> dict:
        return {k: getattr(self, k) for k in ("value", "run", "iterations", "converged_at", "history")}

    def load_state_dict(self, state: Mapping) -> None:
        for k, v in state.items():
            setattr(self, k, list(v) if k == "history" else v)


def level_for(settings: Mapping) -> LearningLevel:
    """A LearningLevel from a phase's ``level`` config block."""
    allowed = {"rule", "step", "cap", "top", "T"}
    phase_keys = {"agreement", "action_fraction", "tolerance", "stop"}  # read by the phase loop
    unknown = set(settings) - allowed - phase_keys
    if unknown:
        raise ValueError(f"level keys {sorted(unknown)} are not known; allowed: {sorted(allowed | phase_keys)}")
    return LearningLevel(**{k: settings[k] for k in allowed if k in settings})
