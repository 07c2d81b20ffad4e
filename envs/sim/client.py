"""A private PyBullet DIRECT physics server with gravity and a ground plane.

Each env owns one client for its whole life: reconnecting or ``resetSimulation`` per episode is slow and leaks
server-side memory, so envs build the world once and only move bodies afterwards.
"""

from __future__ import annotations

import pybullet as p

GRAVITY = -9.8
TIMESTEP = 1.0 / 240.0


class PhysicsClient:
    """Owns one ``p.DIRECT`` connection; every call in this package passes ``id`` as ``physicsClientId``."""

    def __init__(self, timestep: float = TIMESTEP, gravity: float = GRAVITY) -> None:
        self.id = p.connect(p.DIRECT)
        if self.id < 0:
            raise RuntimeError("could not start a PyBullet DIRECT physics server")
        cid = self.id
        p.setGravity(0.0, 0.0, gravity, physicsClientId=cid)
        p.setTimeStep(timestep, physicsClientId=cid)
        # Sorted overlapping pairs make the solver order independent of body-creation history, so an episode
        # replays identically after bodies were parked and reused.
        p.setPhysicsEngineParameter(deterministicOverlappingPairs=1, physicsClientId=cid)
        self.timestep = timestep
        self.plane = p.createMultiBody(
            baseMass=0.0,
            baseCollisionShapeIndex=p.createCollisionShape(p.GEOM_PLANE, physicsClientId=cid),
            physicsClientId=cid,
        )

    @property
    def connected(self) -> bool:
        return self.id >= 0 and p.isConnected(physicsClientId=self.id)

    def close(self) -> None:
        """Disconnect once; later calls do nothing."""
        if self.connected:
            p.disconnect(physicsClientId=self.id)
        self.id = -1
