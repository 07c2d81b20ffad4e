"""A clearance-weighted distance to the goal: the cost of the cheapest way there when travel near obstacles costs more.

Why: paid along the exact shortest path (``goal_metric: path``, :mod:`envs.sim.path_distance`), the reward's
shaping pulls the robot round each box at one robot radius, inside the safety term's margin, and the stage-1
agents froze where the two pulls balanced (README, "Paying progress along the shortest path"). Here a metre
travelled with clearance ``c`` to the nearest box or wall costs ``1 + cost · ((margin − c) / margin)²`` inside the
margin and 1 outside it, the same shape as the safety term, so the cheapest route keeps clear of obstacles
where there is room and still takes a gap the robot fits through (clearance > radius) when that is cheaper.

The field is the solution of the eikonal equation |∇u| = cost(x) on a grid of ``spacing`` (first-order upwind
scheme, Jacobi sweeps until nothing changes), so its level sets are smooth and its steepest descent is not
quantised to grid directions as a graph search on the grid would be. Between nodes it is interpolated
bilinearly. Moving cylinders are ignored: the field is the static scene's.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

SPACING = 0.1  # m between grid nodes, in arenas up to MAX_CELLS * SPACING wide
# larger arenas get a coarser grid, as the sweeps cost ~ cells³: 0.25 m in stage 6's 50 m arena (a reset
# over ten times cheaper than at 0.1 m), where gaps under about two spacings may close
MAX_CELLS = 200
WINDOW = 4  # nodes each side of a query point that the nearest-reachable-node search looks at first
SEED_RADIUS = 2.5  # nodes within this many spacings of the goal start at their exact cost, not from the sweeps


def clearance(x: np.ndarray, y: np.ndarray, centers: np.ndarray, half_extents: np.ndarray,
              arena_size: float) -> np.ndarray:
    """Distance from each point (x[k], y[k]) to the nearest wall or box surface (0 inside a box)."""
    near = np.minimum(np.minimum(x, arena_size - x), np.minimum(y, arena_size - y))
    for (cx, cy), (hx, hy) in zip(centers, half_extents):
        dx = np.maximum(np.abs(x - cx) - hx, 0.0)
        dy = np.maximum(np.abs(y - cy) - hy, 0.0)
        near = np.minimum(near, np.hypot(dx, dy))
    return near


def solve_eikonal(speed_cost: np.ndarray, fixed: np.ndarray, spacing: float, max_sweeps: int) -> np.ndarray:
    """u with |∇u| = speed_cost where finite, u = fixed where fixed is finite; ∞ where the cost is ∞.

    Jacobi iteration of the Godunov upwind update; u only decreases, and it stops when no node changes.
    Written with preallocated buffers (about half the time of the same sums as fresh arrays).
    """
    u = fixed.copy()
    free = ~np.isfinite(fixed)
    f = speed_cost * spacing
    f2 = 2.0 * f * f
    padded = np.full((u.shape[0] + 2, u.shape[1] + 2), np.inf)
    a, b, low, gap, new = (np.empty_like(u) for _ in range(5))
    with np.errstate(invalid="ignore"):  # inf − inf where a node and its neighbours are all unreached
        for _ in range(max_sweeps):
            padded[1:-1, 1:-1] = u
            np.minimum(padded[:-2, 1:-1], padded[2:, 1:-1], out=a)  # the better neighbour along each axis
            np.minimum(padded[1:-1, :-2], padded[1:-1, 2:], out=b)
            np.subtract(a, b, out=gap)
            np.abs(gap, out=gap)
            np.multiply(gap, gap, out=new)  # both axes upwind: (a + b + sqrt(2f² − (a − b)²)) / 2
            np.subtract(f2, new, out=new)
            np.maximum(new, 0.0, out=new)
            np.sqrt(new, out=new)
            new += a
            new += b
            new *= 0.5
            np.minimum(a, b, out=low)  # one axis upwind: min(a, b) + f
            low += f
            np.copyto(new, low, where=gap >= f)
            better = (new < u - 1e-12) & free
            if not better.any():
                break
            np.copyto(u, new, where=better)
    return u


class SafePathField:
    """Clearance-weighted goal distance for a disc of ``radius`` among axis-aligned boxes in [0, arena]²."""

    def __init__(self, goal: Sequence[float], centers: np.ndarray, half_extents: np.ndarray, radius: float,
                 arena_size: float, margin: float, cost: float, spacing: float | None = None) -> None:
        centers = np.asarray(centers, dtype=np.float64).reshape(-1, 2)
        half = np.asarray(half_extents, dtype=np.float64).reshape(-1, 2)
        spacing = max(SPACING, arena_size / MAX_CELLS) if spacing is None else spacing
        n = int(math.ceil(arena_size / spacing - 1e-9)) + 1
        self.spacing, self.n = arena_size / (n - 1), n
        xs = np.linspace(0.0, arena_size, n)
        gx, gy = np.meshgrid(xs, xs, indexing="ij")
        near = clearance(gx, gy, centers, half, arena_size)
        inside = np.clip((margin - near) / margin, 0.0, 1.0) if margin > 0.0 else np.zeros_like(near)
        self.cost = np.where(near > radius, 1.0 + cost * inside * inside, np.inf)
        self.goal = (float(goal[0]), float(goal[1]))
        seed = np.hypot(gx - self.goal[0], gy - self.goal[1])
        fixed = np.where((seed <= SEED_RADIUS * self.spacing) & np.isfinite(self.cost), seed * self.cost, np.inf)
        self.u = solve_eikonal(self.cost, fixed, self.spacing, max_sweeps=8 * n)
        self._finite = np.isfinite(self.u)

    def _nearest_finite(self, x: float, y: float) -> tuple[float, float, float]:
        """(value plus the straight step, node x, node y) of the cheapest reachable node next to (x, y).

        Only nodes within two spacings of the nearest reachable one count, so the step never cuts through
        an obstacle to a cheaper node beyond it. The search looks at a window of nodes round the point and
        widens it until every node that could count lies inside, which gives the whole grid's answer
        (``_nearest_finite_everywhere``) at a few dozen nodes instead of all of them.
        """
        h, last = self.spacing, self.n - 1
        ci, cj = min(max(round(x / h), 0), last), min(max(round(y / h), 0), last)
        w = WINDOW
        while True:
            i0, j0 = max(ci - w, 0), max(cj - w, 0)
            whole = i0 == 0 and j0 == 0 and ci + w >= last and cj + w >= last
            found = self._best_in(x, y, i0, min(ci + w, last), j0, min(cj + w, last))
            # a node outside the window is more than (w + 0.5) spacings away
            if found is not None and (whole or found[3] + 2.0 * h < (w + 0.5) * h):
                return found[:3]
            if whole:
                raise RuntimeError("no reachable node: query() checks for one first")
            w *= 2

    def _best_in(self, x: float, y: float, i0: int, i1: int, j0: int, j1: int) -> tuple | None:
        """The rule of :meth:`_nearest_finite` over nodes [i0, i1] × [j0, j1]: (value, node x, node y,
        distance to the nearest reachable node), or None when none there is reachable."""
        fi, fj = np.nonzero(self._finite[i0:i1 + 1, j0:j1 + 1])
        if not fi.size:
            return None
        fi, fj = fi + i0, fj + j0
        nx, ny = fi * self.spacing, fj * self.spacing
        step = np.hypot(nx - x, ny - y)
        closest = float(step.min())
        near = step <= closest + 2.0 * self.spacing
        k = int(np.argmin(np.where(near, self.u[fi, fj] + step, np.inf)))
        return float(self.u[fi[k], fj[k]] + step[k]), float(nx[k]), float(ny[k]), closest

    def _nearest_finite_everywhere(self, x: float, y: float) -> tuple[float, float, float]:
        """The same rule over the whole grid (the reference the tests hold the windowed search to)."""
        return self._best_in(x, y, 0, self.n - 1, 0, self.n - 1)[:3]

    def query(self, x: float, y: float) -> tuple[float, float, float]:
        """(field value, unit direction x, y of steepest descent) at the point (x, y).

        Inside one grid cell the value is bilinear in the four corner values. Where a corner is unreachable
        (within a radius of an obstacle, so the robot touches it), the value is that of the cheapest reachable
        node next to the point plus the straight step to it, and the direction points at that node. Where no
        node is reachable it falls back to the straight line to the goal.
        """
        h, top = self.spacing, self.n - 2
        fx, fy = x / h, y / h
        i, j = min(max(int(fx), 0), top), min(max(int(fy), 0), top)
        tx, ty = min(max(fx - i, 0.0), 1.0), min(max(fy - j, 0.0), 1.0)
        u = self.u
        v00, v10, v01, v11 = u[i, j], u[i + 1, j], u[i, j + 1], u[i + 1, j + 1]
        if math.isfinite(v00 + v10 + v01 + v11):
            value = (v00 * (1 - tx) + v10 * tx) * (1 - ty) + (v01 * (1 - tx) + v11 * tx) * ty
            gx = ((v10 - v00) * (1 - ty) + (v11 - v01) * ty) / h
            gy = ((v01 - v00) * (1 - tx) + (v11 - v10) * tx) / h
            norm = math.hypot(gx, gy)
            return (float(value), -gx / norm, -gy / norm) if norm > 0.0 else (float(value), 0.0, 0.0)
        if self._finite.any():
            value, nx, ny = self._nearest_finite(x, y)
            dx, dy = nx - x, ny - y
        else:
            dx, dy = self.goal[0] - x, self.goal[1] - y
            value = math.hypot(dx, dy)
        leg = math.hypot(dx, dy)
        return (value, dx / leg, dy / leg) if leg > 0.0 else (value, 0.0, 0.0)
