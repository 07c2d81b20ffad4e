"""Perception datasets made by driving the car in the simulator, as the paper's robot builds its database (§2.2).

Both builders random-walk the car (``forward`` with probability ``forward_prob``, else a uniform other action) in
episodes of ``episode_steps`` decisions, from the layout's start area or, with ``start_anywhere_prob``, from any free
spot. Everything is drawn from one ``numpy`` generator seeded by ``seed``, so a seed fixes a dataset exactly.

- :func:`build_collision_dataset`: every time the front sensor fires, the three views (O_co before concatenation)
  and their collision case C_c ∈ 1..4 (Table 1, from the ultrasonic geometry). Standing still against a wall gives
  the same picture again, so a sample is kept only from a pose (1 cm / 2° grid) not seen before. With ``balance``
  each case gets an equal quota for the first half of ``max_env_steps``; after that any case tops the set up.
- :func:`build_target_dataset`: single views labelled target (≥ ``target_min_pixels`` visible cube pixels) or no
  target (none visible); views with a few pixels are ambiguous and skipped. Episodes start with ``aim_prob`` near
  the cube, so positives are not rare; repeated poses are skipped as above.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from envs.car.search import CarSearchEnv

N_COLLISION_CLASSES = 4  # C_c = 1..4, stored as label C_c - 1


@dataclass(frozen=True)
class DriveConfig:
    """How the data-collecting car drives (see the module docstring)."""

    forward_prob: float = 0.6
    start_anywhere_prob: float = 0.5
    episode_steps: int = 40
    aim_prob: float = 0.5
    aim_distance: tuple[float, float] = (0.25, 1.2)
    max_env_steps: int = 60000

    def __post_init__(self) -> None:
        for name in ("forward_prob", "start_anywhere_prob", "aim_prob"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float) or not 0.0 <= value <= 1.0:
                raise ValueError(f"perception.collect.{name}={value!r} is invalid; allowed: a number in [0, 1]")
        for name in ("episode_steps", "max_env_steps"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ValueError(f"perception.collect.{name}={value!r} is invalid; allowed: an integer >= 1")
        lo, hi = self.aim_distance
        if not 0.0 < lo <= hi:
            raise ValueError(f"perception.collect.aim_distance={list(self.aim_distance)} is invalid; "
                             "allowed: [low, high] with 0 < low <= high")


def collection_env(env_params: Mapping[str, Any], **overrides: Any) -> CarSearchEnv:
    """The car env of ``env.params`` set up for data collection: no success ending, no reward terms needed."""
    params = {k: v for k, v in dict(env_params).items() if k != "reward"}
    return CarSearchEnv(**{**params, "success_source": "external", **overrides})


def _aimed_pose(env: CarSearchEnv, rng: np.random.Generator, drive: DriveConfig,
                target: np.ndarray) -> list[float] | None:
    """A pose within ``aim_distance`` of the target, heading roughly at it (the cube lands in one of the views)."""
    a, margin = env.layout.arena_size, 0.15
    for _ in range(20):
        d, phi = rng.uniform(*drive.aim_distance), rng.uniform(-math.pi, math.pi)
        x, y = target[0] + d * math.cos(phi), target[1] + d * math.sin(phi)
        if margin <= x <= a - margin and margin <= y <= a - margin:
            heading = phi + math.pi + rng.uniform(-1.75, 1.75)  # ±100° around "facing the cube"
            return [x, y, heading]
    return None


def drive(env: CarSearchEnv, rng: np.random.Generator, cfg: DriveConfig, aim: bool = False
          ) -> Iterator[tuple[dict, dict]]:
    """Yield (observation, info) after every reset and step of a random walk, for at most ``max_env_steps`` steps."""
    names = env.config.actions
    forward = names.index("forward") if "forward" in names else None
    others = [i for i in range(len(names)) if i != forward]
    steps = 0
    while steps < cfg.max_env_steps:
        obs, info = env.reset(seed=int(rng.integers(2**31)),
                              options={"start_anywhere": bool(rng.uniform() < cfg.start_anywhere_prob)})
        if aim and rng.uniform() < cfg.aim_prob:
            pose = _aimed_pose(env, rng, cfg, info["target_position"])
            if pose is not None:
                scene = {"target": info["target_position"].tolist()}
                try:
                    obs, info = env.reset(options={**scene, "pose": pose})
                except ValueError:  # the pose overlaps a block: go back to the ordinary start
                    obs, info = env.reset(options={**scene, "pose": info["pose"].tolist()})
        yield obs, info
        for _ in range(cfg.episode_steps):
            if forward is not None and (not others or rng.uniform() < cfg.forward_prob):
                action = forward
            else:
                action = others[int(rng.integers(len(others)))]
            obs, _, terminated, truncated, info = env.step(action)
            steps += 1
            yield obs, info
            if terminated or truncated or steps >= cfg.max_env_steps:
                break


class _Quota:
    """Per-label quotas: ``per_class`` each while ``balanced``, then anything until ``n`` samples are kept."""

    def __init__(self, n: int, n_classes: int, balance: bool) -> None:
        self.n, self.per_class, self.balanced = n, math.ceil(n / n_classes), balance
        self.kept: list[list[tuple]] = [[] for _ in range(n_classes)]

    def wants(self, label: int) -> bool:
        return not self.full and (not self.balanced or len(self.kept[label]) < self.per_class)

    def add(self, label: int, sample: tuple) -> None:
        self.kept[label].append(sample)

    @property
    def full(self) -> bool:
        return sum(len(k) for k in self.kept) >= self.n

    def samples(self) -> list[tuple]:
        return [s for k in self.kept for s in k]


class _SeenPoses:
    """Remembers poses on a 1 cm / 2° grid: a car standing still (blocked, or pushing a wall) repeats its views."""

    def __init__(self, cell: float = 0.01, angle: float = math.radians(2.0)) -> None:
        self.cell, self.angle, self.seen = cell, angle, set()

    def first(self, pose: np.ndarray, view: int = -1) -> bool:
        key = (round(float(pose[0]) / self.cell), round(float(pose[1]) / self.cell),
               round(float(pose[2]) / self.angle), view)
        if key in self.seen:
            return False
        self.seen.add(key)
        return True


def _steps_left_to_balance(step: int, cfg: DriveConfig) -> bool:
    # Balanced quotas for the first half of the step budget; a class still short after that is topped up.
    return step < cfg.max_env_steps // 2


def build_collision_dataset(env_params: Mapping[str, Any], n: int, seed: int, cfg: DriveConfig | None = None,
                            balance: bool = True) -> dict[str, np.ndarray]:
    """``views`` uint8 (n, 3, H, W), ``label`` int64 (n,) = C_c − 1, ``bits`` int8 (n, 3), ``pose`` (n, 3)."""
    cfg = cfg or DriveConfig()
    # Views are rendered here only for samples that are kept (rendering dominates the cost of a step).
    env = collection_env(env_params, camera_trigger="never", views_in_obs=False, max_steps=cfg.episode_steps)
    rng, quota, seen = np.random.default_rng(seed), _Quota(n, N_COLLISION_CLASSES, balance), _SeenPoses()
    try:
        for step, (_, info) in enumerate(drive(env, rng, cfg)):
            quota.balanced = balance and _steps_left_to_balance(step, cfg)
            label = int(info["collision_case"]) - 1
            if label < 0 or not quota.wants(label) or not seen.first(info["pose"]):
                continue
            quota.add(label, (env.capture_views()[0], label, info["collision_bits"], info["pose"]))
            if quota.full:
                break
    finally:
        env.close()
    return _stack(quota.samples(), n, ("views", "label", "bits", "pose"), (np.uint8, np.int64, np.int8, np.float32),
                  rng)


def _may_see_target(env: CarSearchEnv, info: dict, view: int, max_range: float = 2.5) -> bool:
    """Cheap geometric pre-check (bearing inside the view's field, within range) before rendering a positive."""
    eye, target = env.camera_eye, info["target_position"]
    dx, dy = float(target[0]) - eye[0], float(target[1]) - eye[1]
    off = math.remainder(math.atan2(dy, dx) - env.view_yaws[view], 2.0 * math.pi)
    return math.hypot(dx, dy) < max_range and abs(off) < env.horizontal_fov / 2.0 + 0.1


def build_target_dataset(env_params: Mapping[str, Any], n: int, seed: int, cfg: DriveConfig | None = None,
                         balance: bool = True) -> dict[str, np.ndarray]:
    """``image`` uint8 (n, H, W) single views, ``label`` int64 (n,) 1 = target, ``pixels`` int64 (n,)."""
    cfg = cfg or DriveConfig()
    env = collection_env(env_params, camera_trigger="never", views_in_obs=False, max_steps=cfg.episode_steps)
    rng, quota, min_pixels = np.random.default_rng(seed), _Quota(n, 2, balance), env.config.target_min_pixels
    seen = _SeenPoses()
    try:
        for step, (_, info) in enumerate(drive(env, rng, cfg, aim=True)):
            quota.balanced = balance and _steps_left_to_balance(step, cfg)
            if not seen.first(info["pose"]):
                continue
            candidates = [k for k in range(3) if _may_see_target(env, info, k)]
            if quota.wants(1) and candidates:
                views, pixels = env.capture_views(tuple(candidates))
                for view, px in zip(views, pixels):
                    if px >= min_pixels and quota.wants(1):
                        quota.add(1, (view, 1, px))
            if quota.wants(0):  # one random view per step keeps the negatives varied
                views, pixels = env.capture_views((int(rng.integers(3)),))
                if pixels[0] == 0:
                    quota.add(0, (views[0], 0, 0))
            if quota.full:
                break
    finally:
        env.close()
    return _stack(quota.samples(), n, ("image", "label", "pixels"), (np.uint8, np.int64, np.int64), rng)


def _stack(samples: list[tuple], n: int, names: tuple[str, ...], dtypes: tuple,
           rng: np.random.Generator) -> dict[str, np.ndarray]:
    """Columns of the samples in a seeded random order (so any prefix is a fair smaller database)."""
    if len(samples) < n:
        raise RuntimeError(f"collected only {len(samples)} of {n} samples; raise perception.collect.max_env_steps")
    columns = zip(*(samples[i] for i in rng.permutation(len(samples))))
    return {name: np.stack([np.asarray(v, dtype=dt) for v in col]) for name, dt, col in zip(names, dtypes, columns)}


def class_counts(labels: np.ndarray, n_classes: int) -> list[int]:
    return np.bincount(labels, minlength=n_classes).tolist()


def save_dataset(path: Path, data: Mapping[str, np.ndarray]) -> None:
    """Compressed ``.npz``, written to a temporary file and renamed (never half a file)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as fh:
        np.savez_compressed(fh, **data)
    os.replace(tmp, path)


def load_dataset(path: Path) -> dict[str, np.ndarray]:
    with np.load(path) as archive:
        return {k: archive[k] for k in archive.files}
