"""Placing the car and the target, and the dynamic arena's scripted operator (pure NumPy, no physics).

Clearance is checked with circles against the axis-aligned blocks and the walls: the car's circle is its
half-diagonal, so any heading drawn afterwards is collision free. Every loop is bounded and fails with a
:class:`~envs.sim.sampling.SamplingError` naming what leaves too little room.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from envs.car.layouts import Block, SpawnArea
from envs.sim.sampling import SamplingError

MAX_TRIES = 2000


@dataclass(frozen=True)
class Keepout:
    """A disc nothing may overlap (the car, the target)."""

    center: tuple[float, float]
    radius: float


def block_distance(xy: Sequence[float], block: Block) -> float:
    """Distance from a point to a block's footprint (0 inside)."""
    dx = max(abs(xy[0] - block.center[0]) - block.half[0], 0.0)
    dy = max(abs(xy[1] - block.center[1]) - block.half[1], 0.0)
    return math.hypot(dx, dy)


def disc_is_free(xy: Sequence[float], radius: float, blocks: Sequence[Block], arena_size: float) -> bool:
    """Whether a disc lies on the floor and clear of every block."""
    if not (radius <= xy[0] <= arena_size - radius and radius <= xy[1] <= arena_size - radius):
        return False
    return all(block_distance(xy, b) > radius for b in blocks)


def _point_in(rng: np.random.Generator, area: SpawnArea) -> tuple[float, float]:
    weights = np.array([r.area for r in area.regions])
    rect = area.regions[int(rng.choice(len(weights), p=weights / weights.sum()))]
    return float(rng.uniform(rect.low[0], rect.high[0])), float(rng.uniform(rect.low[1], rect.high[1]))


def sample_position(
    rng: np.random.Generator,
    area: SpawnArea | None,
    radius: float,
    blocks: Sequence[Block],
    arena_size: float,
    keepouts: Sequence[Keepout] = (),
    what: str = "position",
) -> tuple[float, float]:
    """A point of ``area`` (the whole floor when None) whose disc of ``radius`` is free of blocks and keep-outs."""
    for _ in range(MAX_TRIES):
        if area is None:
            xy = tuple(float(v) for v in rng.uniform(radius, arena_size - radius, size=2))
        else:
            xy = _point_in(rng, area)
        if disc_is_free(xy, radius, blocks, arena_size) and all(
            math.dist(xy, k.center) > radius + k.radius for k in keepouts
        ):
            return xy
    raise SamplingError(
        f"no free {what} found in {MAX_TRIES} tries (clearance radius {radius:.3f} m); enlarge the layout's "
        f"{what} regions or move blocks away from them"
    )


def sample_heading(rng: np.random.Generator, area: SpawnArea) -> float:
    return float(rng.uniform(*area.heading))


@dataclass(frozen=True)
class Operator:
    """The dynamic arena's scripted operator: every ``every_steps`` decisions it moves ``blocks_per_move`` movable
    blocks, each by a random shift of at most ``max_shift`` m, keeping ``gap`` m from the car, the target, the
    walls and the other blocks. A block with no legal spot within ``tries`` draws stays where it is."""

    every_steps: int = 3
    blocks_per_move: int = 1
    max_shift: float = 0.3
    gap: float = 0.05
    tries: int = 50

    def due(self, step: int) -> bool:
        return step > 0 and step % self.every_steps == 0

    def rearrange(
        self,
        rng: np.random.Generator,
        blocks: Sequence[Block],
        arena_size: float,
        keepouts: Sequence[Keepout],
    ) -> tuple[tuple[Block, ...], tuple[int, ...]]:
        """New block tuple and the indices of the blocks that moved."""
        blocks = list(blocks)
        movable = [i for i, b in enumerate(blocks) if b.movable]
        if not movable:
            return tuple(blocks), ()
        chosen = rng.choice(movable, size=min(self.blocks_per_move, len(movable)), replace=False)
        moved = []
        for i in chosen.tolist():
            others = blocks[:i] + blocks[i + 1:]
            for _ in range(self.tries):
                r, phi = self.max_shift * math.sqrt(rng.uniform()), rng.uniform(-math.pi, math.pi)
                candidate = blocks[i].moved_to((blocks[i].center[0] + r * math.cos(phi),
                                                blocks[i].center[1] + r * math.sin(phi)))
                if self._fits(candidate, others, arena_size, keepouts):
                    blocks[i] = candidate
                    moved.append(i)
                    break
        return tuple(blocks), tuple(moved)

    def _fits(self, block: Block, others: Sequence[Block], arena_size: float, keepouts: Sequence[Keepout]) -> bool:
        (cx, cy), (hx, hy), g = block.center, block.half, self.gap
        if not (hx + g <= cx <= arena_size - hx - g and hy + g <= cy <= arena_size - hy - g):
            return False
        if any(block_distance(k.center, block) <= k.radius + g for k in keepouts):
            return False
        return all(
            abs(cx - o.center[0]) >= hx + o.half[0] + g or abs(cy - o.center[1]) >= hy + o.half[1] + g
            for o in others
        )
