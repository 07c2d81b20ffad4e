"""SphereNav step throughput versus the bare PyBullet calls one step needs, and versus a naive SphereNav.

Two comparisons on the same scenes, same process, repeats interleaved so drifting load hits all alike:

* bare: ``substeps`` × (applyExternalForce + stepSimulation), one pose and one velocity read, one
  ``lidar_rays``-ray rayTestBatch, one getContactPoints, one resetBasePositionAndOrientation per cylinder, on
  the env's own client and bodies, resets not timed. Target: env cost ≤ 1.5 × bare.
* naive (:class:`NaiveSphereNav`): the straightforward way to write the env — reconnect PyBullet and rebuild
  the scene on every reset, read every body's pose each step, one ``rayTest`` per lidar ray. Both it and the
  env are timed over whole episodes (resets included) on the same actions. Target: env ≥ 5 × naive. The
  last column (naive cost / bare cost) bounds that ratio from above, since both must make the bare calls.

Run: ``python benchmarks/env_step.py [--steps N] [--repeats R]``.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time

import numpy as np
import pybullet as p

from envs import SphereNavEnv
from envs.sim.arena import OBSTACLE_HEIGHT, WALL_HEIGHT, WALL_THICKNESS
from envs.sim.client import GRAVITY, TIMESTEP

SCENES = ("stage1", "stage6")


def env_rate(env: SphereNavEnv, actions: np.ndarray) -> float:
    """Steps per second of ``env.step`` alone (resets after an episode ends are not timed)."""
    env.reset(seed=0)
    spent = 0.0
    for action in actions:
        t0 = time.perf_counter()
        _, _, terminated, truncated, _ = env.step(action)
        spent += time.perf_counter() - t0
        if terminated or truncated:
            env.reset()
    return len(actions) / spent


def bare_rate(env: SphereNavEnv, actions: np.ndarray) -> float:
    """Steps per second of the PyBullet calls a step needs, on the env's own client and bodies."""
    env.reset(seed=0)
    cfg, cid, robot = env.config, env.physics_client_id, env.robot_body
    cylinders = env.cylinder_bodies
    angles = 2.0 * np.pi * np.arange(cfg.lidar_rays) / cfg.lidar_rays
    directions = np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=1)
    near, far = directions * cfg.robot_radius, directions * cfg.lidar_range_m
    spots = [(float(c.center[0]), float(c.center[1]), 0.5) for c in env.layout.cylinders]
    forces = [(float(a[0]) * cfg.force_scale, float(a[1]) * cfg.force_scale, 0.0) for a in actions]
    t0 = time.perf_counter()
    for force in forces:
        for body, spot in zip(cylinders, spots):
            p.resetBasePositionAndOrientation(body, spot, (0.0, 0.0, 0.0, 1.0), physicsClientId=cid)
        centre = p.getBasePositionAndOrientation(robot, physicsClientId=cid)[0]
        for _ in range(cfg.substeps):
            p.applyExternalForce(robot, -1, force, centre, p.WORLD_FRAME, physicsClientId=cid)
            p.stepSimulation(physicsClientId=cid)
        centre = p.getBasePositionAndOrientation(robot, physicsClientId=cid)[0]
        p.getBaseVelocity(robot, physicsClientId=cid)
        p.rayTestBatch(centre + near, centre + far, physicsClientId=cid)
        p.getContactPoints(bodyA=robot, physicsClientId=cid)
    return len(forces) / (time.perf_counter() - t0)


class NaiveSphereNav:
    """SphereNav written the straightforward way, as the baseline the env's design is measured against.

    Same physics, scene and sensing as :class:`SphereNavEnv` (its layouts come from a scene-source env's own
    sampler, so both see the same kind of scenes), but: every reset disconnects, reconnects and rebuilds
    the world with new shapes; every step reads the pose of every body and casts each lidar ray on its own.
    """

    def __init__(self, source: SphereNavEnv) -> None:
        self.source, self.cfg, self.cid = source, source.config, -1
        self.goal = np.asarray(self.cfg.goal_xy, dtype=np.float64)

    def _box(self, center: tuple[float, float, float], half: tuple[float, float, float], mass: float = 0.0) -> int:
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=self.cid)
        return p.createMultiBody(mass, shape, -1, center, physicsClientId=self.cid)

    def reset(self, seed: int | None = None) -> np.ndarray:
        cfg = self.cfg
        if self.cid >= 0:
            p.disconnect(physicsClientId=self.cid)
        self.cid = cid = p.connect(p.DIRECT)
        p.setGravity(0.0, 0.0, GRAVITY, physicsClientId=cid)
        p.setTimeStep(TIMESTEP, physicsClientId=cid)
        self.plane = p.createMultiBody(0.0, p.createCollisionShape(p.GEOM_PLANE, physicsClientId=cid),
                                       physicsClientId=cid)
        a, t, hz = cfg.arena_size, WALL_THICKNESS, WALL_HEIGHT / 2.0
        self.walls = [self._box(c, he) for c, he in (
            ((a / 2, -t / 2, hz), (a / 2 + t, t / 2, hz)), ((a / 2, a + t / 2, hz), (a / 2 + t, t / 2, hz)),
            ((-t / 2, a / 2, hz), (t / 2, a / 2, hz)), ((a + t / 2, a / 2, hz), (t / 2, a / 2, hz)))]
        if seed is not None:
            self.source.reset(seed=seed)
        self.layout, start = self.source._sample_scene()
        oz = OBSTACLE_HEIGHT / 2.0
        self.boxes = [self._box((b.center[0], b.center[1], oz), (*b.half_extents, oz)) for b in self.layout.boxes]
        self.cylinders = []
        for c, (x, y) in zip(self.layout.cylinders, self.layout.motion.positions()):
            shape = p.createCollisionShape(p.GEOM_CYLINDER, radius=c.radius, height=OBSTACLE_HEIGHT,
                                           physicsClientId=cid)
            self.cylinders.append(p.createMultiBody(0.0, shape, -1, (x, y, oz), physicsClientId=cid))
        sphere = p.createCollisionShape(p.GEOM_SPHERE, radius=cfg.robot_radius, physicsClientId=cid)
        self.robot = p.createMultiBody(cfg.robot_mass, sphere, -1, (start[0], start[1], cfg.spawn_z),
                                       physicsClientId=cid)
        p.changeDynamics(self.robot, -1, linearDamping=cfg.linear_damping, angularDamping=cfg.angular_damping,
                         lateralFriction=cfg.lateral_friction, physicsClientId=cid)
        self.bodies = [self.plane, *self.walls, *self.boxes, *self.cylinders, self.robot]
        self.steps = 0
        obs, self.distance = self._observe()
        return obs

    def _observe(self) -> tuple[np.ndarray, float]:
        cfg, cid = self.cfg, self.cid
        poses = {body: p.getBasePositionAndOrientation(body, physicsClientId=cid) for body in self.bodies}
        centre = np.asarray(poses[self.robot][0])
        velocity = p.getBaseVelocity(self.robot, physicsClientId=cid)[0]
        ranges = []
        for k in range(cfg.lidar_rays):
            angle = 2.0 * math.pi * k / cfg.lidar_rays
            direction = np.array([math.cos(angle), math.sin(angle), 0.0])
            hit = p.rayTest(centre + direction * cfg.robot_radius, centre + direction * cfg.lidar_range_m,
                            physicsClientId=cid)[0]
            ranges.append(cfg.robot_radius + hit[2] * (cfg.lidar_range_m - cfg.robot_radius))
        rel = self.goal - centre[:2]
        distance = float(np.linalg.norm(rel))
        obs = np.concatenate([ranges, rel / max(distance, 1e-9), [distance], velocity[:2]]).astype(np.float32)
        return obs, distance

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool]:
        cfg, cid = self.cfg, self.cid
        motion = self.layout.motion
        motion.advance(cfg.substeps * TIMESTEP)
        for body, (x, y) in zip(self.cylinders, motion.positions()):
            p.resetBasePositionAndOrientation(body, (x, y, OBSTACLE_HEIGHT / 2.0), (0, 0, 0, 1), physicsClientId=cid)
        force = (float(action[0]) * cfg.force_scale, float(action[1]) * cfg.force_scale, 0.0)
        for _ in range(cfg.substeps):
            centre = p.getBasePositionAndOrientation(self.robot, physicsClientId=cid)[0]
            p.applyExternalForce(self.robot, -1, force, centre, p.WORLD_FRAME, physicsClientId=cid)
            p.stepSimulation(physicsClientId=cid)
        self.steps += 1
        obs, distance = self._observe()
        contacts = p.getContactPoints(bodyA=self.robot, physicsClientId=cid)
        collision = any(c[2] != self.plane for c in contacts)
        success = not collision and distance < cfg.success_radius
        reward = (self.distance - distance) - (10.0 if collision else 0.0) + (10.0 if success else 0.0)
        self.distance = distance
        return obs, reward, collision or success, self.steps >= cfg.max_steps

    def close(self) -> None:
        if self.cid >= 0:
            p.disconnect(physicsClientId=self.cid)
        self.cid = -1


def episodes_rate(env: SphereNavEnv | NaiveSphereNav, actions: np.ndarray) -> float:
    """Steps per second over whole episodes, resets included (the naive env's cost is largely in them)."""
    t0 = time.perf_counter()
    env.reset(seed=0)
    for action in actions:
        out = env.step(action)
        if out[2] or out[3]:
            env.reset()
    return len(actions) / (time.perf_counter() - t0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    actions = np.random.default_rng(0).uniform(-1.0, 1.0, size=(args.steps, 2)).astype(np.float32)
    print(f"load average (1, 5, 15 min) at start: {os.getloadavg()}; {os.cpu_count()} CPUs")
    # naive cost / bare cost bounds env / naive from above: the bare calls are work any implementation does
    print("| scene | env steps/s | bare steps/s | env cost / bare | env steps/s, resets timed | naive steps/s "
          "| env / naive | naive cost / bare |")
    print("|---|---|---|---|---|---|---|---|")
    for scene in SCENES:
        env = SphereNavEnv(preset=scene)
        naive = NaiveSphereNav(SphereNavEnv(preset=scene))
        rates: dict[str, list[float]] = {"env": [], "bare": [], "episodes": [], "naive": []}
        for _ in range(args.repeats):  # interleaved, so drifting machine load hits all alike
            rates["env"].append(env_rate(env, actions))
            rates["bare"].append(bare_rate(env, actions))
            rates["episodes"].append(episodes_rate(env, actions))
            rates["naive"].append(episodes_rate(naive, actions))
        env.close()
        naive.close()
        naive.source.close()
        e, b, ep, nv = (statistics.median(rates[k]) for k in ("env", "bare", "episodes", "naive"))
        print(f"| {scene} | {e:.0f} | {b:.0f} | {b / e:.2f} | {ep:.0f} | {nv:.0f} | {ep / nv:.1f} | {b / nv:.1f} |",
              flush=True)
    print(f"load average (1, 5, 15 min) at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
