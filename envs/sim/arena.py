"""Bodies of a walled arena: four walls, the robot sphere, a goal marker, and pooled boxes and cylinders.

The arena's floor is the square [0, A]²; the walls stand just outside it, so the free floor is exactly A × A.
"""

from __future__ import annotations

from collections.abc import Sequence

import pybullet as p

WALL_THICKNESS = 0.2
WALL_HEIGHT = 2.0
OBSTACLE_HEIGHT = 1.0
# Released obstacles wait far below the ground plane, where no ray or contact can reach them.
PARK_POSITION = (0.0, 0.0, -50.0)
IDENTITY = (0.0, 0.0, 0.0, 1.0)

FLOOR_RGBA = (0.90, 0.90, 0.88, 1.0)
WALL_RGBA = (0.45, 0.45, 0.50, 1.0)
BOX_RGBA = (0.60, 0.42, 0.25, 1.0)
CYLINDER_RGBA = (0.85, 0.30, 0.20, 1.0)
ROBOT_RGBA = (0.15, 0.35, 0.85, 1.0)
GOAL_RGBA = (0.10, 0.75, 0.25, 0.8)


def _static_box(
    client: int, center: Sequence[float], half_extents: Sequence[float], rgba: Sequence[float]
) -> int:
    return p.createMultiBody(
        baseMass=0.0,
        baseCollisionShapeIndex=p.createCollisionShape(
            p.GEOM_BOX, halfExtents=half_extents, physicsClientId=client
        ),
        baseVisualShapeIndex=p.createVisualShape(
            p.GEOM_BOX, halfExtents=half_extents, rgbaColor=rgba, physicsClientId=client
        ),
        basePosition=center,
        physicsClientId=client,
    )


def create_walls(
    client: int, arena_size: float, thickness: float = WALL_THICKNESS, height: float = WALL_HEIGHT
) -> tuple[int, ...]:
    """Four static walls around [0, A]² (south, north, west, east); their inner faces lie on x, y ∈ {0, A}."""
    a, t, hz = arena_size, thickness, height / 2.0
    along_x = (a / 2.0 + t, t / 2.0, hz)
    along_y = (t / 2.0, a / 2.0, hz)
    placements = (
        ((a / 2.0, -t / 2.0, hz), along_x),
        ((a / 2.0, a + t / 2.0, hz), along_x),
        ((-t / 2.0, a / 2.0, hz), along_y),
        ((a + t / 2.0, a / 2.0, hz), along_y),
    )
    return tuple(_static_box(client, c, he, WALL_RGBA) for c, he in placements)


def create_floor(client: int, arena_size: float, thickness: float = 0.002) -> int:
    """A visual-only floor tile over [0, A]² (PyBullet's plane shape has no visual for the TinyRenderer)."""
    half = (arena_size / 2.0, arena_size / 2.0, thickness / 2.0)
    return p.createMultiBody(
        baseMass=0.0,
        baseCollisionShapeIndex=-1,
        baseVisualShapeIndex=p.createVisualShape(
            p.GEOM_BOX, halfExtents=half, rgbaColor=FLOOR_RGBA, physicsClientId=client
        ),
        basePosition=(arena_size / 2.0, arena_size / 2.0, -thickness / 2.0),
        physicsClientId=client,
    )


def create_sphere(
    client: int,
    radius: float,
    mass: float,
    linear_damping: float,
    angular_damping: float,
    lateral_friction: float,
    position: Sequence[float] = (0.0, 0.0, 0.0),
) -> int:
    """The dynamic robot sphere with the given damping and friction."""
    body = p.createMultiBody(
        baseMass=mass,
        baseCollisionShapeIndex=p.createCollisionShape(p.GEOM_SPHERE, radius=radius, physicsClientId=client),
        baseVisualShapeIndex=p.createVisualShape(
            p.GEOM_SPHERE, radius=radius, rgbaColor=ROBOT_RGBA, physicsClientId=client
        ),
        basePosition=position,
        physicsClientId=client,
    )
    p.changeDynamics(
        body,
        -1,
        linearDamping=linear_damping,
        angularDamping=angular_damping,
        lateralFriction=lateral_friction,
        physicsClientId=client,
    )
    return body


def create_marker(
    client: int, position: Sequence[float], radius: float, rgba: Sequence[float] = GOAL_RGBA
) -> int:
    """A visual-only sphere (no collision shape: rays and contacts ignore it), e.g. the goal for rendering."""
    return p.createMultiBody(
        baseMass=0.0,
        baseCollisionShapeIndex=-1,
        baseVisualShapeIndex=p.createVisualShape(
            p.GEOM_SPHERE, radius=radius, rgbaColor=rgba, physicsClientId=client
        ),
        basePosition=position,
        physicsClientId=client,
    )


class ObstaclePool:
    """Hands out static boxes and kinematic cylinders by size and parks them below the floor when released.

    PyBullet never frees a removed body or collision shape (about 3.6 kB per create/remove
    cycle), so rebuilding obstacles every episode would grow memory without bound over a long run. Sizes are
    keyed on a grid of ``resolution`` metres (the sampler draws sizes on the same grid) and each body is
    created once per size, then repositioned.
    """

    def __init__(self, client: int, resolution: float, height: float = OBSTACLE_HEIGHT) -> None:
        if resolution <= 0:
            raise ValueError(f"resolution={resolution!r} must be > 0")
        self._client = client
        self._resolution = resolution
        self.height = height
        self._free: dict[tuple, list[int]] = {}
        self._in_use: list[tuple[tuple, int]] = []
        self.created = 0

    def _steps(self, size: float) -> int:
        return round(size / self._resolution)

    def _create(self, key: tuple) -> int:
        client, res, hz = self._client, self._resolution, self.height / 2.0
        if key[0] == "box":
            half = (key[1] * res, key[2] * res, hz)
            collision = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
            visual = p.createVisualShape(
                p.GEOM_BOX, halfExtents=half, rgbaColor=BOX_RGBA, physicsClientId=client
            )
        else:
            radius = key[1] * res
            collision = p.createCollisionShape(
                p.GEOM_CYLINDER, radius=radius, height=self.height, physicsClientId=client
            )
            visual = p.createVisualShape(
                p.GEOM_CYLINDER,
                radius=radius,
                length=self.height,
                rgbaColor=CYLINDER_RGBA,
                physicsClientId=client,
            )
        self.created += 1
        return p.createMultiBody(
            baseMass=0.0,
            baseCollisionShapeIndex=collision,
            baseVisualShapeIndex=visual,
            basePosition=PARK_POSITION,
            physicsClientId=client,
        )

    def _acquire(self, key: tuple, center: Sequence[float]) -> int:
        free = self._free.get(key)
        body = free.pop() if free else self._create(key)
        self._in_use.append((key, body))
        self.place(body, center)
        return body

    def place(self, body: int, center: Sequence[float]) -> None:
        """Move an obstacle so its footprint is centred on ``center`` (x, y) and it stands on the floor."""
        p.resetBasePositionAndOrientation(
            body, (center[0], center[1], self.height / 2.0), IDENTITY, physicsClientId=self._client
        )

    def box(self, center: Sequence[float], half_extents: Sequence[float]) -> int:
        """A static box with footprint half-extents ``half_extents`` (rounded to the pool's grid)."""
        return self._acquire(("box", self._steps(half_extents[0]), self._steps(half_extents[1])), center)

    def cylinder(self, center: Sequence[float], radius: float) -> int:
        """A mass-0 cylinder of ``radius`` (rounded to the pool's grid), moved kinematically by the caller."""
        return self._acquire(("cylinder", self._steps(radius)), center)

    def park_all(self) -> None:
        """Release every obstacle handed out since the last call."""
        for key, body in self._in_use:
            p.resetBasePositionAndOrientation(body, PARK_POSITION, IDENTITY, physicsClientId=self._client)
            self._free.setdefault(key, []).append(body)
        self._in_use.clear()
