"""The UR3 task's boxes (A_search, A_target) and the TCP lattice that tabular methods index.

The paper gives no box sizes. The defaults come from a later work by the same author (environment notes §3):
A_search centre (0.325, 0, 0.170) m, size (0.20, 0.35, 0.30) m; A_target centre (0.325, 0, 0.095) m, size
(0.125, 0.25, 0.10) m. The start point is this project's choice: 5 cm below the centre of A_search's top face.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

SEARCH_CENTRE = (0.325, 0.0, 0.170)
SEARCH_SIZE = (0.20, 0.35, 0.30)
TARGET_CENTRE = (0.325, 0.0, 0.095)
TARGET_SIZE = (0.125, 0.25, 0.10)
START = (0.325, 0.0, 0.27)
_EPS = 1e-9


def _vec3(name: str, value: Sequence[float]) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.shape != (3,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}={value!r} is invalid; allowed: three finite numbers (x, y, z) in metres")
    return arr


@dataclass(frozen=True)
class Box:
    """An axis-aligned box given by centre and size (metres)."""

    centre: np.ndarray
    size: np.ndarray

    @classmethod
    def of(cls, name: str, centre: Sequence[float], size: Sequence[float]) -> Box:
        c, s = _vec3(f"{name}_centre", centre), _vec3(f"{name}_size", size)
        if np.any(s <= 0):
            raise ValueError(f"{name}_size={list(size)!r} is invalid; allowed: three sizes > 0")
        return cls(c, s)

    @property
    def low(self) -> np.ndarray:
        return self.centre - self.size / 2

    @property
    def high(self) -> np.ndarray:
        return self.centre + self.size / 2

    def contains(self, point: np.ndarray, tol: float = 1e-6) -> bool:
        return bool(np.all(point >= self.low - tol) and np.all(point <= self.high + tol))

    def contains_box(self, other: Box) -> bool:
        return bool(np.all(other.low >= self.low - _EPS) and np.all(other.high <= self.high + _EPS))

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        return rng.uniform(self.low, self.high)


class Lattice:
    """The points start + step · k (k integer) inside a box, numbered 0 .. n-1 for a Q-table."""

    def __init__(self, box: Box, start: np.ndarray, step: float) -> None:
        self.start, self.step = np.asarray(start, dtype=float), float(step)
        self.k_min = np.ceil((box.low - self.start) / self.step - 1e-6).astype(int)
        self.k_max = np.floor((box.high - self.start) / self.step + 1e-6).astype(int)
        self.shape = tuple(int(n) for n in self.k_max - self.k_min + 1)

    @property
    def n(self) -> int:
        return int(np.prod(self.shape))

    def index(self, point: np.ndarray) -> int:
        """Number of the lattice point nearest ``point`` (clipped into the box)."""
        k = np.rint((np.asarray(point) - self.start) / self.step).astype(int)
        k = np.clip(k, self.k_min, self.k_max) - self.k_min
        return int(np.ravel_multi_index(tuple(k), self.shape))

    def point(self, index: int) -> np.ndarray:
        """The position of lattice point ``index``."""
        k = np.array(np.unravel_index(int(index), self.shape)) + self.k_min
        return self.start + self.step * k
