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
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModuleBase
from torchrl.envs import EnvBase

from nrnh_torchrl.envs import gym_unwrapped
from nrnh_torchrl.evaluation.failures import path_length
from nrnh_torchrl.evaluation.metrics import Episode
from nrnh_torchrl.evaluation.rollout import MAX_EVAL_STEPS, episode_from_rollout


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


def _column(td: TensorDictBase, key: str, width: int) -> np.ndarray:
    """A reset value followed by every step's value of an info key (zeros when the env does not report it)."""
    if key not in td.keys():
        return np.zeros((td.shape[0] + 1, width)[: 1 if width == 1 else 2], dtype=np.float32)
    first = td[key][:1]
    return np.concatenate([first.numpy(), td["next", key].numpy()]).astype(np.float32)


def play_recorded(
    env: EnvBase, policy: TensorDictModuleBase, term_names: Sequence[str] = ()
) -> tuple[Episode, Trajectory]:
    """One episode (reset included) with its trajectory; use inside ``rollout.map_episodes``."""
    td0 = env.reset()
    scene = _scene(env)
    cylinders = [_cylinder_centres(env)]
    td = env.rollout(MAX_EVAL_STEPS, policy=policy, break_when_any_done=True, auto_cast_to_device=False,
                     auto_reset=False, tensordict=td0,
                     callback=lambda e, _td: cylinders.append(_cylinder_centres(e)))
    cylinders.append(_cylinder_centres(env))  # the callback skips the last step
    hit = int(td[-1]["next"].get("hit")) if "hit" in td["next"].keys() else 0
    traj = Trajectory(positions=_column(td, "position", 2), goal_distance=_column(td, "goal_distance", 1), hit=hit,
                      cylinders=np.stack(cylinders), **scene)
    return episode_from_rollout(td, term_names), traj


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
