"""Rejection sampling of the robot start and the obstacle layout (pure NumPy).

Clearances are measured from obstacle centres to *anchor regions*: the goal point, plus either the drawn start
point or — when a fixed layout must suit every start — the whole start square. Every loop is bounded and fails
with a :class:`SamplingError` that names the parameters leaving too little room.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from envs.sim.obstacle_motion import (
    MotionDistribution,
    ObstacleMotion,
    orbital_parameters,
    sinusoidal_parameters,
)

# Extra room (m) kept between the robot's surface and any obstacle at the start.
SPAWN_GAP = 0.05


class SamplingError(ValueError):
    """The scene parameters leave no room for a start or an obstacle."""


@dataclass(frozen=True)
class Region:
    """An axis-aligned rectangle [lo, hi] (a point when lo == hi)."""

    lo: tuple[float, float]
    hi: tuple[float, float]

    @classmethod
    def point(cls, xy: Sequence[float]) -> Region:
        return cls((float(xy[0]), float(xy[1])), (float(xy[0]), float(xy[1])))

    def distance_to_point(self, xy: Sequence[float]) -> float:
        dx = max(self.lo[0] - xy[0], 0.0, xy[0] - self.hi[0])
        dy = max(self.lo[1] - xy[1], 0.0, xy[1] - self.hi[1])
        return math.hypot(dx, dy)

    def distance_to_region(self, other: Region) -> float:
        dx = max(self.lo[0] - other.hi[0], 0.0, other.lo[0] - self.hi[0])
        dy = max(self.lo[1] - other.hi[1], 0.0, other.lo[1] - self.hi[1])
        return math.hypot(dx, dy)


@dataclass(frozen=True)
class Box:
    center: tuple[float, float]
    half_extents: tuple[float, float]

    @property
    def footprint(self) -> Region:
        (cx, cy), (hx, hy) = self.center, self.half_extents
        return Region((cx - hx, cy - hy), (cx + hx, cy + hy))


@dataclass(frozen=True)
class Cylinder:
    center: tuple[float, float]
    radius: float


@dataclass(frozen=True)
class LayoutSpec:
    """Everything the layout sampler needs, fixed for the life of an env."""

    arena_size: float
    n_static: int
    n_dynamic: int
    n_orbital: int
    box_half_extent_range: tuple[float, float]
    cylinder_radius_range: tuple[float, float]
    static_clearance: float
    dynamic_clearance: float
    robot_radius: float
    omega_bounds: tuple[float, float]
    size_resolution: float = 0.01
    motion: MotionDistribution = field(default_factory=MotionDistribution)
    max_tries: int = 2000


@dataclass(frozen=True)
class Layout:
    boxes: tuple[Box, ...]
    cylinders: tuple[Cylinder, ...]
    motion: ObstacleMotion

    def start_is_clear(self, start: Sequence[float], spec: LayoutSpec) -> bool:
        """No box footprint or cylinder (at its initial position) overlaps a robot placed at ``start``."""
        room = spec.robot_radius + SPAWN_GAP
        if any(box.footprint.distance_to_point(start) < room for box in self.boxes):
            return False
        for cyl, xy in zip(self.cylinders, self.motion.positions()):
            if math.hypot(xy[0] - start[0], xy[1] - start[1]) < cyl.radius + room:
                return False
        return True


def _quantize(value: float, resolution: float) -> float:
    return round(round(value / resolution) * resolution, 9)  # round again: no 0.7000000000000001


def sample_boxes(rng: np.random.Generator, spec: LayoutSpec, anchors: Sequence[Region]) -> tuple[Box, ...]:
    """Axis-aligned boxes inside the arena, apart from each other, ≥ static_clearance from every anchor."""
    a, res = spec.arena_size, spec.size_resolution
    boxes: list[Box] = []
    for index in range(spec.n_static):
        for _ in range(spec.max_tries):
            hx, hy = (_quantize(rng.uniform(*spec.box_half_extent_range), res) for _ in range(2))
            if 2.0 * max(hx, hy) >= a:
                continue
            box = Box((rng.uniform(hx, a - hx), rng.uniform(hy, a - hy)), (hx, hy))
            fp = box.footprint
            if any(r.distance_to_point(box.center) < spec.static_clearance for r in anchors):
                continue
            if any(r.distance_to_region(fp) < spec.robot_radius + SPAWN_GAP for r in anchors):
                continue
            if any(other.footprint.distance_to_region(fp) <= 0.0 for other in boxes):
                continue
            boxes.append(box)
            break
        else:
            raise SamplingError(
                f"could not place static box {index + 1} of {spec.n_static} in {spec.max_tries} tries: "
                f"arena_size={a}, box_half_extent_range={spec.box_half_extent_range}, "
                f"static_clearance={spec.static_clearance} leave too little room"
            )
    return tuple(boxes)


def sample_cylinders(
    rng: np.random.Generator, spec: LayoutSpec, anchors: Sequence[Region]
) -> tuple[Cylinder, ...]:
    """Cylinder centres inside the motion bounds, ≥ dynamic_clearance from every anchor."""
    lo, hi = spec.motion.boundary_margin, spec.arena_size - spec.motion.boundary_margin
    cylinders: list[Cylinder] = []
    for index in range(spec.n_dynamic):
        for _ in range(spec.max_tries):
            center = (rng.uniform(lo, hi), rng.uniform(lo, hi))
            if lo < hi and all(r.distance_to_point(center) >= spec.dynamic_clearance for r in anchors):
                radius = _quantize(rng.uniform(*spec.cylinder_radius_range), spec.size_resolution)
                cylinders.append(Cylinder(center, radius))
                break
        else:
            raise SamplingError(
                f"could not place dynamic cylinder {index + 1} of {spec.n_dynamic} in {spec.max_tries} "
                f"tries: arena_size={spec.arena_size}, dynamic_clearance={spec.dynamic_clearance} leave too "
                "little room"
            )
    return tuple(cylinders)


def sample_layout(
    rng: np.random.Generator,
    motion_rng: np.random.Generator,
    spec: LayoutSpec,
    anchors: Sequence[Region],
    start: Sequence[float] | None = None,
) -> Layout:
    """Boxes, cylinders and their motion; redrawn while an obstacle overlaps a known ``start``.

    ``rng`` draws the geometry and the motion parameters (a fixed seed gives a fixed layout); ``motion_rng``
    is kept by the motion to redraw frequency targets during the episode.
    """
    margin = spec.motion.boundary_margin
    n_sin = spec.n_dynamic - spec.n_orbital
    for _ in range(spec.max_tries):
        boxes = sample_boxes(rng, spec, anchors)
        cylinders = sample_cylinders(rng, spec, anchors)
        centers = np.array([c.center for c in cylinders], dtype=np.float64).reshape(-1, 2)
        parts = (
            sinusoidal_parameters(rng, centers[:n_sin], spec.omega_bounds, spec.motion),
            orbital_parameters(rng, centers[n_sin:], spec.omega_bounds, spec.motion),
        )
        motion = ObstacleMotion(
            parts, margin, spec.arena_size - margin, spec.omega_bounds, motion_rng, spec.motion
        )
        layout = Layout(boxes, cylinders, motion)
        if start is None or layout.start_is_clear(start, spec):
            return layout
    raise SamplingError(
        f"every one of {spec.max_tries} layouts overlapped the start {tuple(start)}: "
        f"n_static={spec.n_static}, n_dynamic={spec.n_dynamic}, arena_size={spec.arena_size}"
    )


def sample_start(
    rng: np.random.Generator,
    low: float,
    high: float,
    goal: Sequence[float],
    min_goal_distance: float,
    layout: Layout | None,
    spec: LayoutSpec,
) -> np.ndarray:
    """A start uniform in [low, high]², redrawn while within ``min_goal_distance`` of the goal or blocked."""
    for _ in range(spec.max_tries):
        start = rng.uniform(low, high, size=2)
        if math.hypot(start[0] - goal[0], start[1] - goal[1]) < min_goal_distance:
            continue
        if layout is None or layout.start_is_clear(start, spec):
            return start
    raise SamplingError(
        f"no start in [{low}, {high}]² is {min_goal_distance} m from the goal {tuple(goal)} and clear of the "
        f"obstacles after {spec.max_tries} tries; widen start_low/start_high or lower start_goal_min_dist"
    )
