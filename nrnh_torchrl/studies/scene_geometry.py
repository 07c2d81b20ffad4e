"""The geometry of a SphereNav re-test's episodes: what the scenes that many runs fail have in common.

Each episode of a re-test is reset with its own seed (``batched.episode_seeds``), so its scene can be rebuilt
without a policy: the start, the goal and the boxes. Two measures per scene: the clearance at the start (the
shortest lidar range) and whether a box lies across the straight line from start to goal (the line passes within
one robot radius of it), so that the robot must turn away from the goal to get round.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from nrnh_torchrl.core.envs import make_gym_env
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.batched import episode_seeds

# spacing of the points tested along the start-goal line (m); well under any box's half extent
LINE_STEP = 0.02


def box_across(start: Sequence[float], goal: Sequence[float], center: Sequence[float],
               half_extents: Sequence[float], radius: float) -> bool:
    """Whether the segment start→goal passes within ``radius`` of the axis-aligned box."""
    p0, p1 = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    steps = max(2, math.ceil(float(np.hypot(*(p1 - p0))) / LINE_STEP) + 1)
    points = p0 + np.linspace(0.0, 1.0, steps)[:, None] * (p1 - p0)
    outside = np.maximum(np.abs(points - np.asarray(center, dtype=float)) - np.asarray(half_extents, dtype=float), 0)
    return bool((np.hypot(outside[:, 0], outside[:, 1]) < radius).any())


def scene_rows(env_cfg: Mapping, reward_cfg: Mapping | None, seed: int, episodes: int) -> list[dict]:
    """One row per episode of a re-test with configuration seed ``seed``: start clearance, box across the line."""
    env = make_gym_env(env_cfg, reward_cfg)
    base = env.unwrapped
    if not hasattr(base, "layout"):
        env.close()
        raise ConfigError(f"scene geometry needs a SphereNav env; env={env_cfg.get('name')!r} is "
                          f"{type(base).__name__}")
    rows = []
    try:
        goal = base.config.goal_xy
        for i, s in enumerate(episode_seeds(seed, episodes)):
            _, info = env.reset(seed=s)
            start = tuple(float(v) for v in info["position"])
            rows.append({
                "episode": i,
                "start_clearance": float(info["min_lidar"]),
                "box_across": any(box_across(start, goal, b.center, b.half_extents, base.config.robot_radius)
                                  for b in base.layout.boxes),
                "start_goal_distance": math.dist(start, goal),
            })
    finally:
        env.close()
    return rows
