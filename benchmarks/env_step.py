"""SphereNav step throughput versus the bare PyBullet calls one step needs, on the same scene, same process.

The bare loop is: ``substeps`` × (applyExternalForce + stepSimulation), one pose and one velocity read, one
``lidar_rays``-ray rayTestBatch, one getContactPoints, and one resetBasePositionAndOrientation per cylinder.
Target: env cost ≤ 1.5 × bare. Run: ``python benchmarks/env_step.py [--steps N] [--repeats R]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
import pybullet as p

from envs import SphereNavEnv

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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    actions = np.random.default_rng(0).uniform(-1.0, 1.0, size=(args.steps, 2)).astype(np.float32)
    print(f"{'scene':<8} {'env steps/s':>12} {'bare steps/s':>13} {'ratio':>6}")
    for scene in SCENES:
        env = SphereNavEnv(preset=scene)
        env_rates, bare_rates = [], []
        for _ in range(args.repeats):  # interleaved, so drifting machine load hits both alike
            env_rates.append(env_rate(env, actions))
            bare_rates.append(bare_rate(env, actions))
        env.close()
        e, b = statistics.median(env_rates), statistics.median(bare_rates)
        print(f"{scene:<8} {e:>12.0f} {b:>13.0f} {b / e:>6.2f}")


if __name__ == "__main__":
    main()
