"""The UR3 reward (paper eqs. 9–11) as named, weighted terms ``{term: {weight: w, **params}}``.

R = (d(P_prev, P_t) − d(P_now, P_t)) / d(P_init, P_t) + R_s, with R_s = 0.25 when δ = d(P_now, P_t) / d(P_init, P_t)
· 100 ≤ 5 %. That is ``progress`` (weight 1) plus ``reach_bonus`` (weight 0.25, ``threshold_pct`` 5). Two penalty
terms that the paper does not have default to weight 0: ``out_of_bounds`` (−1 on the step that leaves A_search) and
``unreachable`` (−1 on a move the inverse kinematics could not reach).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from numbers import Real
from typing import Any

PAPER_TERMS: dict[str, dict[str, float]] = {
    "progress": {"weight": 1.0},
    "reach_bonus": {"weight": 0.25, "threshold_pct": 5.0},
    "out_of_bounds": {"weight": 0.0},
    "unreachable": {"weight": 0.0},
}
_PARAMS = {"progress": (), "reach_bonus": ("threshold_pct",), "out_of_bounds": (), "unreachable": ()}


@dataclass(frozen=True)
class StepOutcome:
    """What the reward looks at after one step (distances in metres)."""

    previous_distance: float
    distance: float
    initial_distance: float
    out_of_bounds: bool
    unreachable: bool

    @property
    def delta_pct(self) -> float:
        """Eq. 11: the accuracy error δ in per cent of the initial distance."""
        return 100.0 * self.distance / self.initial_distance


def _number(where: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ValueError(f"{where}={value!r} is invalid; allowed: a number")
    return float(value)


class UR3Reward:
    """Weighted sum of the terms; ``terms(outcome)`` gives each term's unweighted value."""

    def __init__(self, terms: Mapping[str, Mapping[str, Any]] | None = None) -> None:
        terms = PAPER_TERMS if terms is None else terms
        if not isinstance(terms, Mapping):
            raise ValueError(f"reward={terms!r} is invalid; allowed: a mapping term -> {{weight: w, **params}}")
        self.weights: dict[str, float] = {}
        self.threshold_pct = 5.0
        for name, spec in terms.items():
            if name not in _PARAMS:
                raise ValueError(f"reward term {name!r} is not known; allowed: {', '.join(_PARAMS)}")
            if not isinstance(spec, Mapping) or "weight" not in spec:
                raise ValueError(f"reward term {name!r}: {spec!r} is invalid; expected {{weight: w, **params}}")
            extra = set(spec) - {"weight", *_PARAMS[name]}
            if extra:
                raise ValueError(f"reward term {name!r}: unknown parameter(s) {sorted(extra)}; "
                                 f"allowed: weight{''.join(', ' + p for p in _PARAMS[name])}")
            self.weights[name] = _number(f"reward.{name}.weight", spec["weight"])
            if name == "reach_bonus":
                self.threshold_pct = _number("reward.reach_bonus.threshold_pct", spec.get("threshold_pct", 5.0))

    @property
    def names(self) -> list[str]:
        return list(self.weights)

    def terms(self, s: StepOutcome) -> dict[str, float]:
        values = {
            "progress": (s.previous_distance - s.distance) / s.initial_distance,
            "reach_bonus": float(s.delta_pct <= self.threshold_pct),
            "out_of_bounds": -float(s.out_of_bounds),
            "unreachable": -float(s.unreachable),
        }
        return {name: values[name] for name in self.weights}

    def __call__(self, s: StepOutcome) -> tuple[float, dict[str, float]]:
        values = self.terms(s)
        return sum(self.weights[k] * v for k, v in values.items()), values
