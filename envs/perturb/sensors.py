"""Range-sensor perturbations (lidar rays, ultrasonic readings): noise, missed returns, quantisation, stuck rays."""

from __future__ import annotations

import numpy as np


class RangeSensorModel:
    """Turns true ranges into the readings of an imperfect sensor, in this order: Gaussian noise (absolute and
    proportional σ), missed returns (the maximum range), quantisation, clipping to [0, max range], stuck rays.

    ``start`` begins an episode: it draws which rays are stuck; their first reading is then held all episode.
    """

    def __init__(self, *, max_range: float, noise_m: float = 0.0, noise_rel: float = 0.0, dropout: float = 0.0,
                 quantum_m: float = 0.0, stuck: float = 0.0) -> None:
        self.max_range = float(max_range)
        self.noise_m, self.noise_rel, self.dropout = noise_m, noise_rel, dropout
        self.quantum_m, self.stuck = quantum_m, stuck
        self._stuck_mask: np.ndarray | None = None
        self._stuck_values: np.ndarray | None = None

    def start(self, rng: np.random.Generator, n: int) -> None:
        self._stuck_mask = rng.random(n) < self.stuck if self.stuck > 0.0 else None
        self._stuck_values = None

    def __call__(self, ranges: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        out = np.array(ranges, dtype=np.float64)
        if self.noise_m > 0.0 or self.noise_rel > 0.0:
            sigma = np.sqrt(self.noise_m**2 + (self.noise_rel * out) ** 2)
            out += sigma * rng.standard_normal(out.shape)
        if self.dropout > 0.0:
            out[rng.random(out.shape) < self.dropout] = self.max_range
        if self.quantum_m > 0.0:
            out = np.round(out / self.quantum_m) * self.quantum_m
        np.clip(out, 0.0, self.max_range, out=out)
        if self._stuck_mask is not None:
            if self._stuck_values is None:
                self._stuck_values = out.copy()
            out[self._stuck_mask] = self._stuck_values[self._stuck_mask]
        return out.astype(np.asarray(ranges).dtype, copy=False)
