"""The length of the shortest path to the goal around the static boxes, and the direction it starts in.

Why: the curriculum reward pays progress along the straight line to the goal. With a box across that line,
every way round it first costs progress, so standing still in front of the box is a local optimum of the
shaping (the stage-1 freezes, README). Paid along the shortest collision-free path instead (``goal_metric:
path``, not in the thesis), getting round the box is progress from the first step.

Exact for the sphere's centre among boxes grown by its radius (a visibility graph): the shortest path runs
straight between the goal and corners of the grown boxes. Grown boxes have square corners, so the path keeps
slightly more than one radius from a box corner. Corners the centre cannot reach (beyond the walls grown
inwards, or inside another grown box) are dropped, which closes gaps narrower than the robot. Moving
cylinders are ignored: the path is the static scene's.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

# corners sit this far outside their grown box, and sight lines are tested against boxes shrunk by TOUCH,
# so a line along a box's side, or from one of its corners, is not blocked by that box
CORNER_GAP = 1e-3
TOUCH = 1e-6


def blocked(starts: np.ndarray, ends: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """[N] whether segment starts[i] → ends[i] crosses the open interior of any box [lo_b, hi_b] ([B, 2])."""
    if len(lo) == 0:
        return np.zeros(len(starts), dtype=bool)
    p, d = starts[:, None, :], (ends - starts)[:, None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        t1, t2 = (lo[None] - p) / d, (hi[None] - p) / d
    still = d == 0.0
    inside = (p > lo[None]) & (p < hi[None])
    t_in = np.where(still, np.where(inside, -np.inf, np.inf), np.minimum(t1, t2))
    t_out = np.where(still, np.where(inside, np.inf, -np.inf), np.maximum(t1, t2))
    enter = np.maximum(t_in.max(-1), 0.0)
    leave = np.minimum(t_out.min(-1), 1.0)
    return (enter < leave).any(-1)


class PathDistance:
    """Shortest-path distance to ``goal`` for a disc of ``radius`` among axis-aligned boxes in [0, arena]²."""

    def __init__(self, goal: Sequence[float], centers: np.ndarray, half_extents: np.ndarray, radius: float,
                 arena_size: float) -> None:
        centers = np.asarray(centers, dtype=np.float64).reshape(-1, 2)
        half = np.asarray(half_extents, dtype=np.float64).reshape(-1, 2) + radius
        self.lo, self.hi = centers - half + TOUCH, centers + half - TOUCH
        signs = np.array([[-1, -1], [-1, 1], [1, -1], [1, 1]], dtype=np.float64)
        corners = (centers[:, None, :] + signs[None] * (half[:, None, :] + CORNER_GAP)).reshape(-1, 2)
        reachable = np.all((corners >= radius) & (corners <= arena_size - radius), axis=1)
        inside = np.any(np.all((corners[:, None] > self.lo[None]) & (corners[:, None] < self.hi[None]), -1), -1)
        self.goal = np.asarray(goal, dtype=np.float64)
        self.nodes = np.concatenate([self.goal[None], corners[reachable & ~inside]])  # node 0: the goal
        self.to_goal = self._dijkstra()

    def _dijkstra(self) -> np.ndarray:
        """Path length from every node to the goal over the sight lines between nodes (a dense graph)."""
        n = len(self.nodes)
        a, b = np.repeat(np.arange(n), n), np.tile(np.arange(n), n)
        length = np.linalg.norm(self.nodes[a] - self.nodes[b], axis=1)
        length[blocked(self.nodes[a], self.nodes[b], self.lo, self.hi)] = np.inf
        length = length.reshape(n, n)
        best, done = np.full(n, np.inf), np.zeros(n, dtype=bool)
        best[0] = 0.0
        for _ in range(n):
            k = int(np.argmin(np.where(done, np.inf, best)))
            if not math.isfinite(best[k]):
                break
            done[k] = True
            best = np.minimum(best, best[k] + length[k])
        return best

    def _outside(self, point: np.ndarray) -> np.ndarray:
        """``point``, or where it leaves the grown boxes it is in by the shortest axis move (it touches them)."""
        for _ in range(len(self.lo)):  # one box at a time; pushed out of one, it may sit in a neighbour
            inside = np.all((point > self.lo) & (point < self.hi), axis=1)
            if not inside.any():
                break
            b = int(np.argmax(inside))
            depth = np.concatenate([point - self.lo[b], self.hi[b] - point])  # to the low x, y, high x, y sides
            side = int(np.argmin(depth))
            point = point.copy()
            point[side % 2] = self.lo[b, side % 2] - CORNER_GAP if side < 2 else self.hi[b, side % 2] + CORNER_GAP
        return point

    def query(self, x: float, y: float) -> tuple[float, float, float]:
        """(path length, unit direction x, y of its first leg) from the point (x, y).

        A point within a grown box (the robot touches the box) is first moved out of it by the shortest axis
        move, which the length includes. Where no node is in sight, which a point in the arena's reachable
        part cannot be, it falls back to the straight line.
        """
        point = np.array([x, y], dtype=np.float64)
        start = self._outside(point)
        starts = np.broadcast_to(start, self.nodes.shape)
        total = np.linalg.norm(self.nodes - start, axis=1) + self.to_goal
        total[blocked(starts, self.nodes, self.lo, self.hi)] = np.inf
        k = int(np.argmin(total))
        if not math.isfinite(total[k]):
            k, start, total = 0, point, np.linalg.norm(self.nodes - point, axis=1)
        length = float(total[k] + np.linalg.norm(start - point))
        dx, dy = self.nodes[k] - point
        leg = math.hypot(dx, dy)
        return (length, dx / leg, dy / leg) if leg > 0.0 else (length, 0.0, 0.0)
