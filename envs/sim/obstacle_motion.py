"""Planar motion of the dynamic obstacles (pure NumPy, no physics).

Both thesis patterns are one formula, p = c + amp ⊙ sin(θ + φ) with θ advancing at ω rad/s:

* sinusoidal: amp ~ U(0, 1.8)², φ ~ U(0, 2π)², and ω wanders — a target ω* ~ U(ω bounds) is redrawn every
  U(1.2, 3.0) s of sim time and ω ← (1 − s)·ω + s·ω* each step (s = 0.04);
* orbital: x = cx + ax·cos θ, y = cy + ay·sin θ, i.e. the same sinusoid with phases (θ₀ + π/2, θ₀),
  ax, ay ~ U(0.8, 1.8), and a constant ω (its target equals ω, so the smoothing leaves it untouched).

Positions are clipped to [low, high] per axis (the arena shrunk by a margin).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np


@dataclass(frozen=True)
class MotionDistribution:
    """Distributions of the motion parameters (defaults: the thesis curriculum code)."""

    amplitude_range: tuple[float, float] = (0.0, 1.8)
    min_amplitude: float = 0.5
    amplitude_redraw_range: tuple[float, float] = (0.9, 1.8)
    retarget_interval: tuple[float, float] = (1.2, 3.0)
    smoothing: float = 0.04
    orbit_axis_range: tuple[float, float] = (0.8, 1.8)
    boundary_margin: float = 0.8


class MotionParameters(NamedTuple):
    """Per-obstacle parameters of p = c + amp ⊙ sin(θ + φ); arrays of shape (n, 2) or (n,)."""

    centers: np.ndarray
    amplitudes: np.ndarray
    phases: np.ndarray
    omegas: np.ndarray
    wandering: np.ndarray  # bool: does ω chase a redrawn target?


def sinusoidal_parameters(
    rng: np.random.Generator,
    centers: np.ndarray,
    omega_bounds: tuple[float, float],
    dist: MotionDistribution = MotionDistribution(),
) -> MotionParameters:
    """Draw sinusoidal parameters; an amplitude shorter than ``min_amplitude`` gets one axis redrawn."""
    centers = np.asarray(centers, dtype=np.float64).reshape(-1, 2)
    n = len(centers)
    amplitudes = rng.uniform(*dist.amplitude_range, size=(n, 2))
    for i in range(n):
        if np.linalg.norm(amplitudes[i]) < dist.min_amplitude:
            amplitudes[i, rng.integers(2)] = rng.uniform(*dist.amplitude_redraw_range)
    phases = rng.uniform(0.0, 2.0 * np.pi, size=(n, 2))
    omegas = rng.uniform(*omega_bounds, size=n)
    return MotionParameters(centers, amplitudes, phases, omegas, np.ones(n, dtype=bool))


def orbital_parameters(
    rng: np.random.Generator,
    centers: np.ndarray,
    omega_bounds: tuple[float, float],
    dist: MotionDistribution = MotionDistribution(),
) -> MotionParameters:
    """Draw elliptical orbits: semi-axes ~ U(orbit_axis_range)², start angle θ₀ ~ U(0, 2π), constant ω."""
    centers = np.asarray(centers, dtype=np.float64).reshape(-1, 2)
    n = len(centers)
    axes = rng.uniform(*dist.orbit_axis_range, size=(n, 2))
    theta0 = rng.uniform(0.0, 2.0 * np.pi, size=n)
    phases = np.stack([theta0 + np.pi / 2.0, theta0], axis=1)
    omegas = rng.uniform(*omega_bounds, size=n)
    return MotionParameters(centers, axes, phases, omegas, np.zeros(n, dtype=bool))


def _concat(arrays: list[np.ndarray], tail: tuple[int, ...], dtype: type) -> np.ndarray:
    if not arrays:
        return np.zeros((0, *tail), dtype=dtype)
    return np.concatenate([np.asarray(a, dtype=dtype).reshape(-1, *tail) for a in arrays])


class ObstacleMotion:
    """Advances n obstacles along p = c + amp ⊙ sin(θ + φ); wandering ones retarget ω from ``rng``."""

    def __init__(
        self,
        parts: Sequence[MotionParameters],
        low: float,
        high: float,
        omega_bounds: tuple[float, float],
        rng: np.random.Generator | None = None,
        dist: MotionDistribution = MotionDistribution(),
    ) -> None:
        if low > high:
            raise ValueError(f"motion bounds low={low!r} > high={high!r}")
        self.centers = _concat([part.centers for part in parts], (2,), np.float64)
        self.amplitudes = _concat([part.amplitudes for part in parts], (2,), np.float64)
        self.phases = _concat([part.phases for part in parts], (2,), np.float64)
        self.omegas = _concat([part.omegas for part in parts], (), np.float64)
        self.wandering = _concat([part.wandering for part in parts], (), bool)
        n = len(self.centers)
        self.theta = np.zeros(n)
        self.low, self.high = float(low), float(high)
        self.omega_bounds = (float(omega_bounds[0]), float(omega_bounds[1]))
        self.dist = dist
        k = int(self.wandering.sum())
        if k and rng is None:
            raise ValueError("wandering (sinusoidal) obstacles need an rng to redraw their frequency targets")
        self._rng = rng
        # A non-wandering obstacle's target is its own ω, so smoothing (ω += s·(ω* − ω)) leaves it exact.
        self.omega_targets = self.omegas.copy()
        self.time = 0.0
        self.retarget_at = np.full(n, np.inf)  # sim time of each obstacle's next target redraw
        if k:
            self.omega_targets[self.wandering] = rng.uniform(*self.omega_bounds, size=k)
            self.retarget_at[self.wandering] = rng.uniform(*dist.retarget_interval, size=k)
        self._next_retarget = float(self.retarget_at.min()) if n else math.inf
        self._buf = np.empty((n, 2))

    def __len__(self) -> int:
        return len(self.centers)

    def positions(self) -> np.ndarray:
        """Current (n, 2) positions, clipped to [low, high]."""
        buf = self._buf
        np.add(self.theta[:, None], self.phases, out=buf)
        np.sin(buf, out=buf)
        buf *= self.amplitudes
        buf += self.centers
        np.maximum(buf, self.low, out=buf)
        np.minimum(buf, self.high, out=buf)
        return buf.copy()

    def advance(self, dt: float) -> None:
        """θ += ω·dt; redraw the targets whose time has come; ω ← ω + s·(ω* − ω)."""
        self.theta += self.omegas * dt
        self.time += dt
        if self.time >= self._next_retarget:  # a plain-float test keeps the common step free of array work
            due = self.retarget_at <= self.time
            k = int(due.sum())
            self.omega_targets[due] = self._rng.uniform(*self.omega_bounds, size=k)
            self.retarget_at[due] += self._rng.uniform(*self.dist.retarget_interval, size=k)
            self._next_retarget = float(self.retarget_at.min())
        self.omegas += self.dist.smoothing * (self.omega_targets - self.omegas)
