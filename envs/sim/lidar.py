"""A planar lidar: ``n_rays`` horizontal rays at equal angular spacing, cast with one ``rayTestBatch``.

Ray k points at angle 2πk/n from the world +x axis (counter-clockwise), or from a given heading. Rays start on
a circle of ``start_offset`` around the centre (the robot's surface), so the robot's own body can never be hit,
but ranges are reported from the centre and capped at ``max_range``.
"""

from __future__ import annotations

from collections.abc import Sequence
from operator import itemgetter

import numpy as np
import pybullet as p

_FRACTION = itemgetter(2)  # rayTestBatch hit tuple: (body, link, fraction, position, normal)


class PlanarLidar:
    """Precomputes the ray offsets once; :meth:`scan` is one ``rayTestBatch`` plus a few array operations."""

    def __init__(
        self,
        client: int,
        n_rays: int,
        max_range: float,
        start_offset: float = 0.0,
        report_fraction: bool = False,
    ) -> None:
        if isinstance(n_rays, bool) or not isinstance(n_rays, int | np.integer) or n_rays < 1:
            raise ValueError(f"lidar rays={n_rays!r} is invalid; allowed: an integer >= 1")
        if not 0.0 <= start_offset < max_range:
            raise ValueError(
                f"lidar max_range={max_range!r} must exceed start_offset={start_offset!r} (and offset >= 0)"
            )
        self._client = client
        self.n_rays = int(n_rays)
        self.max_range = float(max_range)
        self.start_offset = float(start_offset)
        self.report_fraction = report_fraction
        angles = 2.0 * np.pi * np.arange(self.n_rays) / self.n_rays
        self.directions = np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=1)
        self._near = self.directions * self.start_offset
        self._far = self.directions * self.max_range
        self._span = self.max_range - self.start_offset
        self._from = np.empty_like(self._near)
        self._to = np.empty_like(self._far)
        self._turned = np.zeros_like(self.directions)

    @property
    def high(self) -> float:
        """Largest value :meth:`scan` can return."""
        return 1.0 if self.report_fraction else self.max_range

    def scan(self, center: Sequence[float], heading: tuple[float, float] | None = None) -> np.ndarray:
        """Ranges (m) from ``center`` to the first hit along each ray, or raw hit fractions in fraction mode.

        ``heading`` (a unit vector (cos θ, sin θ)) turns every ray by θ, so that ray 0 points along it.
        Fraction mode reproduces the published thesis code, which fed ``rayTestBatch``'s hit fraction (0–1 of
        the ray's length) to the agent as if it were metres.
        """
        if heading is None:
            np.add(center, self._near, out=self._from)
            np.add(center, self._far, out=self._to)
        else:
            c, s = heading
            d, t = self.directions, self._turned
            t[:, 0] = c * d[:, 0] - s * d[:, 1]
            t[:, 1] = s * d[:, 0] + c * d[:, 1]
            np.add(center, t * self.start_offset, out=self._from)
            np.add(center, t * self.max_range, out=self._to)
        hits = p.rayTestBatch(self._from, self._to, physicsClientId=self._client)
        fractions = np.fromiter(map(_FRACTION, hits), dtype=np.float64, count=self.n_rays)
        if self.report_fraction:
            return fractions
        fractions *= self._span
        fractions += self.start_offset
        return np.minimum(fractions, self.max_range, out=fractions)
