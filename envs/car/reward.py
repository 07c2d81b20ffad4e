"""The NRNH-AR reward (paper eq. 11) as named, weighted terms ``{term: {weight: w}}``.

r = +10 if the target is detected, −1 if the car collides (front blocked or body contact), −0.1 otherwise. The
three terms are mutually exclusive indicators with signed features (``target`` = +1, ``collision`` = −1,
``step`` = −1, exactly one of them non-zero per step), so Σ weight × term with the paper's weights 10, 1, 0.1
is eq. 11, and changing a weight changes just that case.
"""

from __future__ import annotations

from collections.abc import Mapping
from numbers import Real
from typing import Any

import numpy as np

TERM_NAMES = ("target", "collision", "step")
PAPER_TERMS: dict[str, dict[str, float]] = {"target": {"weight": 10.0}, "collision": {"weight": 1.0},
                                            "step": {"weight": 0.1}}


class CarReward:
    """Weighted indicator terms; ``names`` orders ``info['reward_terms']``."""

    def __init__(self, terms: Mapping[str, Mapping[str, Any]] | None = None) -> None:
        terms = PAPER_TERMS if terms is None else terms
        if not isinstance(terms, Mapping):
            raise ValueError(f"reward={terms!r} is invalid; allowed: a mapping term -> {{weight: w}}")
        for name, spec in terms.items():
            if name not in TERM_NAMES:
                raise ValueError(f"reward term {name!r} is not known; allowed: {', '.join(TERM_NAMES)}")
            if not isinstance(spec, Mapping) or set(spec) != {"weight"}:
                raise ValueError(f"reward term {name!r}: {spec!r} is invalid; expected {{weight: w}}")
            w = spec["weight"]
            if isinstance(w, bool) or not isinstance(w, Real) or not np.isfinite(w):
                raise ValueError(f"reward term {name!r}: weight={w!r} is invalid; allowed: a finite number")
        self.names = tuple(terms)
        self.weights = np.array([float(terms[n]["weight"]) for n in self.names])

    def __len__(self) -> int:
        return len(self.names)

    def __call__(self, detected: bool, collided: bool, out: np.ndarray) -> float:
        """Fill ``out`` with each term's unweighted value and return the weighted sum."""
        case = "target" if detected else "collision" if collided else "step"
        feature = {"target": 1.0, "collision": -1.0, "step": -1.0}
        for i, name in enumerate(self.names):
            out[i] = feature[name] if name == case else 0.0
        return float(self.weights @ out)
