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

import numpy as np
from tensordict.nn import TensorDictModuleBase
from torchrl.envs import EnvBase

from nrnh_torchrl.envs import gym_unwrapped
from nrnh_torchrl.evaluation.direct import DirectPolicy
from nrnh_torchrl.evaluation.failures import path_length
from nrnh_torchrl.evaluation.metrics import Episode, outcome_of
from nrnh_torchrl.evaluation.rollout import MAX_EVAL_STEPS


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


def _cylinder_centres(env: EnvBase) -> np.ndarray:
    layout = getattr(gym_unwrapped(env), "layout", None)
    if layout is None or not layout.cylinders:
        return np.zeros((0, 2), dtype=np.float32)
    return np.asarray(layout.motion.positions(), dtype=np.float32).reshape(-1, 2)


def _scene(env: EnvBase) -> dict:
    """Arena size, goal, success radius and boxes of the current episode (zeros for envs without a scene)."""
    unwrapped = gym_unwrapped(env)
    cfg, layout = getattr(unwrapped, "config", None), getattr(unwrapped, "layout", None)
    boxes = [(*b.center, *b.half_extents) for b in layout.boxes] if layout is not None else []
    radii = [c.radius for c in layout.cylinders] if layout is not None else []
    return {
        "arena_size": float(getattr(cfg, "arena_size", 0.0)),
        "goal": np.asarray(getattr(cfg, "goal_xy", (0.0, 0.0)), dtype=np.float32),
        "success_radius": float(getattr(cfg, "success_radius", 0.0)),
        "boxes": np.asarray(boxes, dtype=np.float32).reshape(-1, 4),
        "cylinder_radii": np.asarray(radii, dtype=np.float32),
    }


def play_recorded(
    env: EnvBase, policy: TensorDictModuleBase, term_names: Sequence[str] = ()
) -> tuple[Episode, Trajectory]:
    """One episode (reset included) with its trajectory; use inside ``rollout.map_episodes``.

    Steps the gymnasium env directly (``evaluation.direct``): same policy, same frozen statistics, same env
    stream as a TorchRL rollout, without its per-step wrapper cost.
    """
    act = DirectPolicy.for_env(policy, env)
    g = gym_unwrapped(env)
    obs, info = g.reset()
    scene = _scene(env)
    positions, distances, cylinders = [info.get("position", (0.0, 0.0))], [info.get("goal_distance", 0.0)], []
    cylinders.append(_cylinder_centres(env))
    ret, length, done = 0.0, 0, False
    while not done and length < MAX_EVAL_STEPS:
        obs, reward, terminated, truncated, info = g.step(act(obs))
        ret += float(reward)
        length += 1
        done = terminated or truncated
        positions.append(info.get("position", (0.0, 0.0)))
        distances.append(info.get("goal_distance", 0.0))
        cylinders.append(_cylinder_centres(env))
    terms = None
    if term_names and "episode_reward_terms" in info:
        terms = dict(zip(term_names, np.asarray(info["episode_reward_terms"]).tolist(), strict=True))
    episode = Episode(ret=ret, length=length, terms=terms,
                      outcome=outcome_of(bool(info.get("success", False)), bool(info.get("collision", False))))
    traj = Trajectory(positions=np.asarray(positions, dtype=np.float32).reshape(-1, 2),
                      goal_distance=np.asarray(distances, dtype=np.float32).reshape(-1), hit=int(info.get("hit", 0)),
                      cylinders=np.stack(cylinders), **scene)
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
