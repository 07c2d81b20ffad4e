"""Evaluation episodes with their paths: robot positions, goal distances and obstacles at every step.

Failure analysis and trajectory plots need more than a return. The robot's positions come from
``info["position"]`` (reset and every step); SphereNav's scene (arena, goal, boxes, moving cylinders) is read
from the env itself, the cylinders once after the reset and after every step. Saved per configuration as
one compressed ``.npz``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from pathlib import Path

import gymnasium as gym
import numpy as np

from nrnh_torchrl.evaluation.failures import path_length
from nrnh_torchrl.evaluation.metrics import Episode, outcome_of


@dataclass(frozen=True)
class Trajectory:
    """One episode's path from reset to its last step (T steps → T + 1 rows)."""

    positions: np.ndarray  # (T+1, 2) robot xy
    goal_distance: np.ndarray  # (T+1,)
    hit: int  # info["hit"] at the last step (SphereNav: 0 none, 1 wall, 2 box, 3 cylinder, 4 ground)
    arena_size: float
    goal: np.ndarray  # (2,)
    success_radius: float
    boxes: np.ndarray  # (k, 4): centre x, y, half extent x, y
    cylinder_radii: np.ndarray  # (m,)
    cylinders: np.ndarray  # (T+1, m, 2) centres

    @property
    def path_length(self) -> float:
        """Metres travelled: the sum of the step displacements."""
        return path_length(self.positions)

    @property
    def succeeded(self) -> bool:
        """The env's success rule, read back from the path: no collision, last goal distance inside the radius."""
        return self.hit == 0 and float(self.goal_distance[-1]) < self.success_radius


def _cylinder_centres(g: gym.Env) -> np.ndarray:
    layout = getattr(g, "layout", None)
    if layout is None or not layout.cylinders:
        return np.zeros((0, 2), dtype=np.float32)
    return np.asarray(layout.motion.positions(), dtype=np.float32).reshape(-1, 2)


def _scene(g: gym.Env) -> dict:
    """Arena size, goal, success radius and boxes of the current episode (zeros for envs without a scene)."""
    cfg, layout = getattr(g, "config", None), getattr(g, "layout", None)
    boxes = [(*b.center, *b.half_extents) for b in layout.boxes] if layout is not None else []
    radii = [c.radius for c in layout.cylinders] if layout is not None else []
    return {
        "arena_size": float(getattr(cfg, "arena_size", 0.0)),
        "goal": np.asarray(getattr(cfg, "goal_xy", (0.0, 0.0)), dtype=np.float32),
        "success_radius": float(getattr(cfg, "success_radius", 0.0)),
        "boxes": np.asarray(boxes, dtype=np.float32).reshape(-1, 4),
        "cylinder_radii": np.asarray(radii, dtype=np.float32),
    }


class EpisodeRecorder:
    """Collects one episode of a gymnasium env (call right after its reset), then gives (Episode, Trajectory)."""

    def __init__(self, g: gym.Env, info: dict) -> None:
        self.g, self.scene = g, _scene(g)
        self.positions, self.distances = [info.get("position", (0.0, 0.0))], [info.get("goal_distance", 0.0)]
        self.cylinders = [_cylinder_centres(g)]
        self.ret, self.length = 0.0, 0

    def step(self, reward: float, info: dict) -> None:
        self.ret += float(reward)
        self.length += 1
        self.positions.append(info.get("position", (0.0, 0.0)))
        self.distances.append(info.get("goal_distance", 0.0))
        self.cylinders.append(_cylinder_centres(self.g))

    def finish(self, info: dict, term_names: Sequence[str] = ()) -> tuple[Episode, Trajectory]:
        terms = None
        if term_names and "episode_reward_terms" in info:
            terms = dict(zip(term_names, np.asarray(info["episode_reward_terms"]).tolist(), strict=True))
        episode = Episode(ret=self.ret, length=self.length, terms=terms,
                          outcome=outcome_of(bool(info.get("success", False)), bool(info.get("collision", False))))
        traj = Trajectory(positions=np.asarray(self.positions, dtype=np.float32).reshape(-1, 2),
                          goal_distance=np.asarray(self.distances, dtype=np.float32).reshape(-1),
                          hit=int(info.get("hit", 0)), cylinders=np.stack(self.cylinders), **self.scene)
        return episode, traj


def save_trajectories(path: Path, trajectories: Sequence[Trajectory]) -> Path:
    """All of a configuration's trajectories in one compressed ``.npz`` (keys ``e<index>_<field>``)."""
    arrays = {f"e{i:04d}_{f.name}": np.asarray(getattr(t, f.name))
              for i, t in enumerate(trajectories) for f in fields(Trajectory)}
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(path, n=np.asarray(len(trajectories)), **arrays)
    return path


def load_trajectories(path: Path) -> list[Trajectory]:
    """Inverse of :func:`save_trajectories`."""
    with np.load(path) as data:
        out = []
        for i in range(int(data["n"])):
            values = {f.name: data[f"e{i:04d}_{f.name}"] for f in fields(Trajectory)}
            values["hit"] = int(values["hit"])
            for name in ("arena_size", "success_radius"):
                values[name] = float(values[name])
            out.append(Trajectory(**values))
        return out
