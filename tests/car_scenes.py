"""Crafted car scenes for the tests: a layout file with exactly the given blocks, and the sensor-head geometry."""

from __future__ import annotations

import math
from pathlib import Path

import yaml

from envs.car.search import CarSearchEnv

# Default car geometry (envs/car/config.py): the sensor head sits this far ahead of the rear axle.
HEAD_AHEAD = 0.16 / 2 + 0.235 / 2 + 0.02


def write_layout(tmp_path: Path, blocks: list[dict], arena: float = 2.0, name: str = "scene") -> Path:
    """A layout file with ``blocks`` ({center, size}), start and target regions in opposite corners."""
    data = {
        "name": name,
        "arena_size": arena,
        "blocks": blocks,
        "start": {"regions": [{"low": [0.3, 0.3], "high": [0.4, 0.4]}], "heading_deg": [0.0, 0.0]},
        "target": {"regions": [{"low": [arena - 0.2, arena - 0.2], "high": [arena - 0.1, arena - 0.1]}]},
    }
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def scene_env(tmp_path: Path, blocks: list[dict], arena: float = 2.0, **kwargs) -> CarSearchEnv:
    return CarSearchEnv(layout=str(write_layout(tmp_path, blocks, arena)), **kwargs)


def head(pose: tuple[float, float, float]) -> tuple[float, float]:
    x, y, th = pose
    return x + HEAD_AHEAD * math.cos(th), y + HEAD_AHEAD * math.sin(th)
