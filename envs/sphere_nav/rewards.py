"""Named reward terms and their weighted sum, built from a mapping ``{term: {weight: w, **params}}``.

Each term's feature carries its own sign (penalties are ≤ 0), so weights are the positive magnitudes printed
in the thesis. Setting a weight to 0 or leaving a term out ablates it. Terms read a :class:`RewardState` of
plain floats, which the env refills in place every step.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from numbers import Real
from typing import Any, ClassVar

import numpy as np


@dataclass(slots=True)
class RewardState:
    """What a reward term may look at after one env step."""

    distance: float = 0.0  # goal distance d_t (m): straight-line, or along the shortest path (goal_metric: path)
    previous_distance: float = 0.0  # d_{t-1}
    action_x: float = 0.0
    action_y: float = 0.0
    velocity_x: float = 0.0
    velocity_y: float = 0.0
    goal_dir_x: float = 0.0  # unit vector robot → goal, or along the path's first leg (0, 0 at the goal)
    goal_dir_y: float = 0.0
    min_lidar: float = math.inf  # the smallest lidar reading, in the units the agent sees
    step_displacement: float = 0.0  # xy distance moved during this step (m)
    success: bool = False
    collision: bool = False
    timeout: bool = False


def _clip_bounds(name: str, clip: Sequence[float | None] | None) -> tuple[float, float] | None:
    if clip is None:
        return None
    if isinstance(clip, str) or not isinstance(clip, Sequence) or len(clip) != 2:
        raise ValueError(
            f"{name}: clip={clip!r} is invalid; allowed: null or [low, high] (either may be null)"
        )
    lo = -math.inf if clip[0] is None else float(clip[0])
    hi = math.inf if clip[1] is None else float(clip[1])
    if not lo <= hi:
        raise ValueError(f"{name}: clip={list(clip)!r} has low > high")
    return lo, hi


def _positive(name: str, param: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, Real) or not value > 0:
        raise ValueError(f"{name}: {param}={value!r} is invalid; allowed: a number > 0")
    return float(value)


def _choice(name: str, param: str, value: str, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise ValueError(f"{name}: {param}={value!r} is invalid; allowed: {', '.join(allowed)}")
    return value


class RewardTerm:
    """A feature of the step; ``params`` are its keyword arguments."""

    name: ClassVar[str]

    def __call__(self, s: RewardState) -> float:
        raise NotImplementedError


class Distance(RewardTerm):
    """−d_t: the baseline's dense pull."""

    name = "distance"

    def __call__(self, s: RewardState) -> float:
        return -s.distance


class Progress(RewardTerm):
    """d_{t−1} − d_t, optionally clipped (the refined reward caps it to [0, 0.5])."""

    name = "progress"

    def __init__(self, clip: Sequence[float | None] | None = None) -> None:
        self.clip = _clip_bounds(self.name, clip)

    def __call__(self, s: RewardState) -> float:
        delta = s.previous_distance - s.distance
        if self.clip is not None:
            delta = min(max(delta, self.clip[0]), self.clip[1])
        return delta


class Time(RewardTerm):
    """−1 per step."""

    name = "time"

    def __call__(self, s: RewardState) -> float:
        return -1.0


class Control(RewardTerm):
    """−‖a‖² (``squared``) or −‖a‖₂ (``l2``)."""

    name = "control"

    def __init__(self, norm: str = "squared") -> None:
        self.squared = _choice(self.name, "norm", norm, ("squared", "l2")) == "squared"

    def __call__(self, s: RewardState) -> float:
        sq = s.action_x * s.action_x + s.action_y * s.action_y
        return -sq if self.squared else -math.sqrt(sq)


class Safety(RewardTerm):
    """−((m − d_min)/m)^p inside the margin m (or −(m − d_min)^p unnormalised), else 0."""

    name = "safety"

    def __init__(self, margin: float = 0.9, power: float = 2.0, normalize: bool = True) -> None:
        self.margin = _positive(self.name, "margin", margin)
        self.power = _positive(self.name, "power", power)
        self.scale = 1.0 / self.margin if normalize else 1.0

    def __call__(self, s: RewardState) -> float:
        gap = self.margin - s.min_lidar
        return -((gap * self.scale) ** self.power) if gap > 0.0 else 0.0


class Alignment(RewardTerm):
    """v̂ · ĝ, optionally clipped; 0 while the robot is (nearly) still."""

    name = "alignment"

    def __init__(self, clip: Sequence[float | None] | None = None, min_speed: float = 1e-6) -> None:
        self.clip = _clip_bounds(self.name, clip)
        self.min_speed = _positive(self.name, "min_speed", min_speed)

    def __call__(self, s: RewardState) -> float:
        speed = math.hypot(s.velocity_x, s.velocity_y)
        if speed < self.min_speed:
            return 0.0
        cos = (s.velocity_x * s.goal_dir_x + s.velocity_y * s.goal_dir_y) / speed
        if self.clip is not None:
            cos = min(max(cos, self.clip[0]), self.clip[1])
        return cos


class Slow(RewardTerm):
    """−‖v‖·(m − d_min)/m inside the margin (or −‖v‖·(m − d_min) unnormalised): slow down near obstacles."""

    name = "slow"

    def __init__(self, margin: float = 1.1, normalize: bool = True) -> None:
        self.margin = _positive(self.name, "margin", margin)
        self.scale = 1.0 / self.margin if normalize else 1.0

    def __call__(self, s: RewardState) -> float:
        gap = self.margin - s.min_lidar
        return -math.hypot(s.velocity_x, s.velocity_y) * gap * self.scale if gap > 0.0 else 0.0


class Stall(RewardTerm):
    """−1 when the robot moved less than ``threshold`` metres this step."""

    name = "stall"

    def __init__(self, threshold: float = 0.004) -> None:
        self.threshold = _positive(self.name, "threshold", threshold)

    def __call__(self, s: RewardState) -> float:
        return -1.0 if s.step_displacement < self.threshold else 0.0


class GoalShaping(RewardTerm):
    """Long-range pull: 1 − tanh(d) (``tanh``) or 1/(d + 1) (``inverse``)."""

    name = "goal_shaping"

    def __init__(self, kind: str = "tanh") -> None:
        self.tanh = _choice(self.name, "kind", kind, ("tanh", "inverse")) == "tanh"

    def __call__(self, s: RewardState) -> float:
        return 1.0 - math.tanh(s.distance) if self.tanh else 1.0 / (s.distance + 1.0)


class Terminal(RewardTerm):
    """The signed bonus or penalty of the episode's outcome, paid on its last step."""

    name = "terminal"

    def __init__(self, success: float = 0.0, collision: float = 0.0, timeout: float = 0.0) -> None:
        for param, value in (("success", success), ("collision", collision), ("timeout", timeout)):
            if isinstance(value, bool) or not isinstance(value, Real) or not math.isfinite(value):
                raise ValueError(f"{self.name}: {param}={value!r} is invalid; allowed: a finite number")
        self.success, self.collision, self.timeout = float(success), float(collision), float(timeout)

    def __call__(self, s: RewardState) -> float:
        if s.success:
            return self.success
        if s.collision:
            return self.collision
        return self.timeout if s.timeout else 0.0


TERMS: dict[str, type[RewardTerm]] = {
    cls.name: cls
    for cls in (Distance, Progress, Time, Control, Safety, Alignment, Slow, Stall, GoalShaping, Terminal)
}


def term_params(name: str) -> tuple[str, ...]:
    """The parameter names a term accepts (besides ``weight``)."""
    params = inspect.signature(TERMS[name].__init__).parameters.values()
    named = (inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY)
    return tuple(p.name for p in params if p.kind in named and p.name != "self")


def build_term(name: str, params: Mapping[str, Any]) -> RewardTerm:
    """One term from its name and parameters, with errors that list what is allowed."""
    if name not in TERMS:
        raise ValueError(f"unknown reward term {name!r}; allowed: {', '.join(TERMS)}")
    allowed = term_params(name)
    unknown = sorted(set(params) - set(allowed))
    if unknown:
        raise ValueError(
            f"reward term {name!r} has unknown parameter(s) {unknown}; allowed: weight, {', '.join(allowed)}"
            if allowed
            else f"reward term {name!r} has unknown parameter(s) {unknown}; it takes only a weight"
        )
    return TERMS[name](**params)


class WeightedReward:
    """Σ_k w_k · term_k(state), keeping each weighted value for logging."""

    def __init__(self, terms: Mapping[str, Mapping[str, Any]]) -> None:
        if not isinstance(terms, Mapping):
            raise ValueError(
                f"reward={terms!r} is invalid; allowed: a mapping term -> {{weight: w, **params}}"
            )
        pairs = []
        for name, spec in terms.items():
            if not isinstance(spec, Mapping) or "weight" not in spec:
                raise ValueError(
                    f"reward term {name!r}: {spec!r} is invalid; expected {{weight: w, **params}}"
                )
            weight = spec["weight"]
            if isinstance(weight, bool) or not isinstance(weight, Real) or not math.isfinite(weight):
                raise ValueError(
                    f"reward term {name!r}: weight={weight!r} is invalid; allowed: a finite number"
                )
            params = {k: v for k, v in spec.items() if k != "weight"}
            pairs.append((float(weight), build_term(str(name), params)))
        self.names: tuple[str, ...] = tuple(str(name) for name in terms)
        self._pairs = tuple(pairs)

    def __len__(self) -> int:
        return len(self._pairs)

    def __call__(self, state: RewardState, out: np.ndarray) -> float:
        """Write the weighted term values into ``out`` (in :attr:`names` order) and return their sum."""
        values = [w * term(state) for w, term in self._pairs]
        out[:] = values
        return sum(values)
