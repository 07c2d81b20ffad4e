"""Kinematic model of the NRNH-AR car (paper eqs. 13–15): ẋ1 = u1 cos θ, ẋ2 = u1 sin θ, θ̇ = u2 (pure NumPy).

The paper's inputs are the drive speed u1 and the turn rate u2. A car-like robot sets u2 through its steering
angle δ, u2 = u1 · tan(δ) / L (bicycle relation, wheelbase L), so the path's curvature — and the turning radius
R = L / tan δ — depends on the steering only, not on the speed. Each substep integrates the arc exactly, so a
constant command traces a true circle of radius R however coarse the substeps are.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

# Below this curvature (1/m) a substep is integrated as a straight line (the arc formula divides by κ).
STRAIGHT_CURVATURE = 1e-9


@dataclass(frozen=True)
class Segment:
    """One timed command: signed speed u1 (m/s), steering as a fraction of full lock (+ = left), duration (s)."""

    speed: float
    steer: float
    duration: float


@dataclass(frozen=True)
class CarGeometry:
    """Body size (m) and steering of the car; defaults are the paper's 235 × 132 × 180 mm robot."""

    length: float = 0.235
    width: float = 0.132
    height: float = 0.18
    wheelbase: float = 0.16
    max_steer_deg: float = 30.0

    def curvature(self, steer: float) -> float:
        """Path curvature κ = tan(δ) / L for steering ``steer`` ∈ [-1, 1] (δ = steer × max steer)."""
        return math.tan(math.radians(steer * self.max_steer_deg)) / self.wheelbase

    @property
    def min_turn_radius(self) -> float:
        return 1.0 / abs(self.curvature(1.0))


def advance(x: float, y: float, theta: float, speed: float, curvature: float, dt: float) -> tuple[float, float, float]:
    """The pose after driving ``dt`` seconds at ``speed`` along a path of constant ``curvature``."""
    ds = speed * dt
    if abs(curvature) < STRAIGHT_CURVATURE:
        return x + ds * math.cos(theta), y + ds * math.sin(theta), theta
    new_theta = theta + ds * curvature
    x += (math.sin(new_theta) - math.sin(theta)) / curvature
    y -= (math.cos(new_theta) - math.cos(theta)) / curvature
    return x, y, new_theta


def substeps(segment: Segment, max_dt: float) -> tuple[int, float]:
    """How many equal substeps of at most ``max_dt`` cover ``segment``, and their length."""
    n = max(1, math.ceil(segment.duration / max_dt - 1e-9))
    return n, segment.duration / n


def wrap_angle(theta: float) -> float:
    """``theta`` in [-π, π)."""
    return (theta + math.pi) % (2.0 * math.pi) - math.pi
