"""An HC-SR04-like ultrasonic range sensor: a horizontal fan of rays, the nearest echo wins.

The real sensor's beam is a cone of about 15°; a fan of ``n_rays`` rays across ``beam_deg`` at the sensor's height
stands in for it. Readings are clipped to the sensor's range [``min_range``, ``max_range``] (2–400 cm): closer than
2 cm still reads 2 cm, no echo within 4 m reads 4 m. Several directions (the servo's three angles) are measured in
one ``rayTestBatch``.
"""

from __future__ import annotations

from collections.abc import Sequence
from operator import itemgetter

import numpy as np
import pybullet as p

_FRACTION = itemgetter(2)  # rayTestBatch hit tuple: (body, link, fraction, position, normal)


class Ultrasonic:
    """Measures ranges from one origin along several headings; ``offsets`` are the fan's angles (rad)."""

    def __init__(
        self,
        client: int,
        min_range: float = 0.02,
        max_range: float = 4.0,
        beam_deg: float = 15.0,
        n_rays: int = 5,
    ) -> None:
        if not 0.0 <= min_range < max_range:
            raise ValueError(f"ultrasonic range [{min_range}, {max_range}] is invalid; allowed: 0 <= min < max")
        if isinstance(n_rays, bool) or not isinstance(n_rays, int) or n_rays < 1:
            raise ValueError(f"ultrasonic n_rays={n_rays!r} is invalid; allowed: an integer >= 1")
        self._client = client
        self.min_range, self.max_range = float(min_range), float(max_range)
        half = np.radians(beam_deg) / 2.0
        self.offsets = np.linspace(-half, half, n_rays) if n_rays > 1 else np.zeros(1)

    def measure(self, origin: Sequence[float], headings: Sequence[float]) -> np.ndarray:
        """Range (m) along each heading (world yaw, rad) from ``origin`` (x, y, z)."""
        angles = (np.asarray(headings, dtype=np.float64)[:, None] + self.offsets[None, :]).ravel()
        start = np.repeat(np.asarray(origin, dtype=np.float64)[None, :], angles.size, axis=0)
        end = start.copy()
        end[:, 0] += self.max_range * np.cos(angles)
        end[:, 1] += self.max_range * np.sin(angles)
        hits = p.rayTestBatch(start, end, physicsClientId=self._client)
        fractions = np.fromiter(map(_FRACTION, hits), dtype=np.float64, count=angles.size)
        ranges = fractions.reshape(len(headings), -1).min(axis=1) * self.max_range
        return np.clip(ranges, self.min_range, self.max_range)
