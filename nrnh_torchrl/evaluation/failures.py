"""Why an episode failed (thesis §4.1 failure modes), from its outcome, last contact and trajectory.

Rules, first match wins:

- success → not a failure.
- collision whose trajectory came within the goal's success radius → ``goal_radius_collision`` (the refined
  reward's "aggressive goal reaching": the episode would have succeeded but for the contact).
- other collisions by what was hit (SphereNav ``info["hit"]``): 1 → ``wall_collision``, 2 (box) →
  ``static_collision``, 3 (cylinder) → ``moving_collision``, 4 → ``ground_contact`` (legacy mode only, where the
  published code counted touching the floor as a wall collision); anything else → ``other``.
- timeouts look at the *tail*, the last ``tail_fraction`` of the episode's positions: if all of it lies within
  ``freeze_radius`` metres of its centroid → ``freezing_timeout`` (standing still, or dithering in place, to stay
  safe, §3.5.4; the extent and not the path length decides, so jitter does not count as motion); else if the tail
  loops at least ``circle_turns`` times around its own centroid (:func:`loop_turns`) →
  ``circling_timeout``; else ``other`` (wandering, oscillating back and forth, figures of eight, pushing along
  a wall).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, fields

import numpy as np

from nrnh_torchrl.core.errors import ConfigError, known_keys

FAILURE_KINDS = (
    "wall_collision",
    "static_collision",
    "moving_collision",
    "goal_radius_collision",
    "ground_contact",
    "freezing_timeout",
    "circling_timeout",
    "other",
)
HIT_KINDS = {1: "wall_collision", 2: "static_collision", 3: "moving_collision", 4: "ground_contact"}


@dataclass(frozen=True)
class FailureRules:
    """Thresholds of the timeout rules (see the module docstring)."""

    freeze_radius: float = 0.5
    circle_turns: float = 2.0
    tail_fraction: float = 0.5

    @classmethod
    def from_cfg(cls, cfg: Mapping | None) -> FailureRules:
        cfg = known_keys("failures", cfg, [f.name for f in fields(cls)])
        rules = cls(**{k: float(v) for k, v in cfg.items()})
        if not (rules.freeze_radius >= 0 and rules.circle_turns > 0 and 0 < rules.tail_fraction <= 1):
            raise ConfigError(f"failures={cfg!r} is invalid; allowed: freeze_radius >= 0, circle_turns > 0, "
                              "0 < tail_fraction <= 1")
        return rules


def loop_turns(xy: np.ndarray) -> float:
    """Signed loops around the points' centroid, from the area they sweep: Σ (pᵢ − c) × (pᵢ₊₁ − c) / (2π·mean|p − c|²).

    n for n turns of a circle (less for flat ellipses), 0 for motion along a line however often it reverses,
    which an angle count around the centroid would get wrong when the path runs through it.
    """
    if len(xy) < 3:
        return 0.0
    rel = np.asarray(xy, dtype=np.float64) - np.mean(xy, axis=0)
    spread = float(np.mean(np.sum(rel * rel, axis=1)))
    if spread == 0.0:
        return 0.0
    swept = float(np.sum(rel[:-1, 0] * rel[1:, 1] - rel[:-1, 1] * rel[1:, 0]))
    return swept / (2 * math.pi * spread)


def tail(positions: np.ndarray, fraction: float) -> np.ndarray:
    """The last ``fraction`` of the positions (at least two)."""
    k = max(2, math.ceil(fraction * len(positions)))
    return np.asarray(positions)[-k:]


def extent(xy: np.ndarray) -> float:
    """The largest distance of a point from the points' centroid (m)."""
    rel = np.asarray(xy, dtype=np.float64) - np.mean(xy, axis=0)
    return float(np.sqrt(np.max(np.sum(rel * rel, axis=1)))) if len(rel) else 0.0


def path_length(positions: np.ndarray) -> float:
    """Metres travelled along the points: the sum of the step displacements."""
    if len(positions) < 2:
        return 0.0
    return float(np.linalg.norm(np.diff(np.asarray(positions, dtype=np.float64), axis=0), axis=1).sum())


def classify_failure(
    outcome: str,
    hit: int,
    positions: np.ndarray,
    goal_distance: np.ndarray,
    success_radius: float,
    rules: FailureRules = FailureRules(),
) -> str | None:
    """The failure kind of one episode (``None`` for a success)."""
    if outcome == "success":
        return None
    if outcome == "collision":
        if len(goal_distance) and float(np.min(goal_distance)) < success_radius:
            return "goal_radius_collision"
        return HIT_KINDS.get(int(hit), "other")
    if outcome != "timeout":
        raise ValueError(f"outcome={outcome!r} is invalid; allowed: success, collision, timeout")
    end = tail(positions, rules.tail_fraction)
    if extent(end) < rules.freeze_radius:
        return "freezing_timeout"
    if abs(loop_turns(end)) >= rules.circle_turns:
        return "circling_timeout"
    return "other"


def count_failures(kinds: Iterable[str | None]) -> dict[str, int]:
    """Counts of every failure kind (zeros included), successes skipped."""
    counts = dict.fromkeys(FAILURE_KINDS, 0)
    for kind in kinds:
        if kind is not None:
            counts[kind] += 1
    return counts
