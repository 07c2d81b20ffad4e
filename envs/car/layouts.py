"""Car arena layouts: data files (YAML or JSON) with walls, blocks, and start and target regions.

File format (all lengths in metres; the floor is the square [0, A]², walls stand just outside it)::

    name: car_static_a            # optional, defaults to the file's stem
    arena_size: 2.0               # A (> 0)
    wall_height: 0.30             # optional, default 0.30
    wall_thickness: 0.05          # optional, default 0.05
    block_height: 0.15            # optional, default 0.15 (every block has this height)
    blocks:                       # optional list of axis-aligned boxes, each inside the floor
      - {center: [0.8, 0.6], size: [0.40, 0.10]}              # size = full x and y extents
      - {center: [1.2, 1.4], size: [0.10, 0.50], movable: false}
    start:
      regions: [{low: [0.2, 0.2], high: [0.5, 0.5]}]         # one or more rectangles (low <= high)
      heading_deg: [0.0, 90.0]                                # heading range, drawn uniformly
    target:
      regions: [{low: [1.5, 1.5], high: [1.8, 1.8]}]

A start or target position is drawn uniformly from the union of its regions (by area; a point region
``low == high`` has weight as if it were 1 mm²) and redrawn until the car or the cube is clear of every block.
``movable`` (default true) marks the blocks the scripted operator of the dynamic arena may rearrange. Unknown
keys are errors, so a misspelt field never silently falls back to a default. A bare name resolves to
``envs/assets/layouts/<name>.yaml`` (or ``.json``); anything with a path separator or suffix is a file path.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

LAYOUT_DIR = Path(__file__).resolve().parents[1] / "assets" / "layouts"
_TOP_KEYS = ("name", "arena_size", "wall_height", "wall_thickness", "block_height", "blocks", "start", "target")
_BLOCK_KEYS = ("center", "size", "movable")
_REGION_KEYS = ("low", "high")
POINT_AREA = 1e-6


class LayoutError(ValueError):
    """A layout file is missing, unreadable or malformed; the message names the file and the field."""


@dataclass(frozen=True)
class Block:
    """An axis-aligned block: centre (x, y) and half-extents (x, y)."""

    center: tuple[float, float]
    half: tuple[float, float]
    movable: bool = True

    def moved_to(self, center: Sequence[float]) -> Block:
        return Block((float(center[0]), float(center[1])), self.half, self.movable)


@dataclass(frozen=True)
class Rect:
    low: tuple[float, float]
    high: tuple[float, float]

    @property
    def area(self) -> float:
        return max((self.high[0] - self.low[0]) * (self.high[1] - self.low[1]), POINT_AREA)


@dataclass(frozen=True)
class SpawnArea:
    """Where something is placed at reset: rectangles, and (for the car) a heading range in radians."""

    regions: tuple[Rect, ...]
    heading: tuple[float, float] = (-math.pi, math.pi)


@dataclass(frozen=True)
class CarLayout:
    name: str
    arena_size: float
    blocks: tuple[Block, ...]
    start: SpawnArea
    target: SpawnArea
    wall_height: float = 0.30
    wall_thickness: float = 0.05
    block_height: float = 0.15


class _Reader:
    """Checks one parsed file, raising LayoutError('<file>: <field> ...') on the first problem."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, field: str, problem: str) -> LayoutError:
        return LayoutError(f"layout {self.source}: field '{field}' {problem}")

    def mapping(self, field: str, value: Any, keys: Sequence[str], required: Sequence[str]) -> Mapping:
        if not isinstance(value, Mapping):
            raise self.fail(field, f"must be a mapping with keys {', '.join(keys)}; got {value!r}")
        for key in value:
            if key not in keys:
                raise self.fail(f"{field}.{key}" if field else str(key), f"is not known; allowed: {', '.join(keys)}")
        for key in required:
            if key not in value:
                raise self.fail(f"{field}.{key}" if field else key, "is missing")
        return value

    def number(self, field: str, value: Any, positive: bool = False) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            raise self.fail(field, f"must be a finite number; got {value!r}")
        if positive and value <= 0:
            raise self.fail(field, f"must be > 0; got {value!r}")
        return float(value)

    def pair(self, field: str, value: Any, positive: bool = False) -> tuple[float, float]:
        if isinstance(value, str) or not isinstance(value, Sequence) or len(value) != 2:
            raise self.fail(field, f"must be a list of 2 numbers; got {value!r}")
        return self.number(f"{field}[0]", value[0], positive), self.number(f"{field}[1]", value[1], positive)

    def inside(self, field: str, xy: tuple[float, float], size: float) -> None:
        if not all(0.0 <= v <= size for v in xy):
            raise self.fail(field, f"{list(xy)} lies outside the floor [0, {size}]²")

    def block(self, field: str, value: Any, size: float) -> Block:
        spec = self.mapping(field, value, _BLOCK_KEYS, ("center", "size"))
        center = self.pair(f"{field}.center", spec["center"])
        full = self.pair(f"{field}.size", spec["size"], positive=True)
        self.inside(f"{field}.center", center, size)
        movable = spec.get("movable", True)
        if not isinstance(movable, bool):
            raise self.fail(f"{field}.movable", f"must be true or false; got {movable!r}")
        return Block(center, (full[0] / 2.0, full[1] / 2.0), movable)

    def area(self, field: str, value: Any, size: float, with_heading: bool) -> SpawnArea:
        keys = ("regions", "heading_deg") if with_heading else ("regions",)
        spec = self.mapping(field, value, keys, ("regions",))
        regions = spec["regions"]
        if isinstance(regions, str) or not isinstance(regions, Sequence) or not regions:
            raise self.fail(f"{field}.regions", f"must be a non-empty list of {{low, high}}; got {regions!r}")
        rects = []
        for i, region in enumerate(regions):
            where = f"{field}.regions[{i}]"
            self.mapping(where, region, _REGION_KEYS, _REGION_KEYS)
            low, high = self.pair(f"{where}.low", region["low"]), self.pair(f"{where}.high", region["high"])
            if low[0] > high[0] or low[1] > high[1]:
                raise self.fail(where, f"has low {list(low)} > high {list(high)}")
            self.inside(f"{where}.low", low, size)
            self.inside(f"{where}.high", high, size)
            rects.append(Rect(low, high))
        if "heading_deg" not in spec:
            return SpawnArea(tuple(rects))
        lo, hi = self.pair(f"{field}.heading_deg", spec["heading_deg"])
        if lo > hi:
            raise self.fail(f"{field}.heading_deg", f"has low {lo} > high {hi}")
        return SpawnArea(tuple(rects), (math.radians(lo), math.radians(hi)))


def parse_layout(data: Any, source: str = "<data>", default_name: str = "layout") -> CarLayout:
    """Validate a parsed layout mapping; LayoutError names ``source`` and the offending field."""
    r = _Reader(source)
    spec = r.mapping("", data, _TOP_KEYS, ("arena_size", "start", "target"))
    size = r.number("arena_size", spec["arena_size"], positive=True)
    name = spec.get("name", default_name)
    if not isinstance(name, str) or not name:
        raise r.fail("name", f"must be a non-empty string; got {name!r}")
    blocks = spec.get("blocks") or []
    if isinstance(blocks, str) or not isinstance(blocks, Sequence):
        raise r.fail("blocks", f"must be a list; got {blocks!r}")
    heights = {k: r.number(k, spec[k], positive=True) for k in ("wall_height", "wall_thickness", "block_height")
               if k in spec}
    return CarLayout(
        name=name,
        arena_size=size,
        blocks=tuple(r.block(f"blocks[{i}]", b, size) for i, b in enumerate(blocks)),
        start=r.area("start", spec["start"], size, with_heading=True),
        target=r.area("target", spec["target"], size, with_heading=False),
        **heights,
    )


def layout_path(name_or_path: str | Path) -> Path:
    """A bundled layout's file for a bare name, else the given path."""
    text = str(name_or_path)
    if "/" in text or "\\" in text or Path(text).suffix:
        return Path(text).expanduser()
    for suffix in (".yaml", ".yml", ".json"):
        candidate = LAYOUT_DIR / f"{text}{suffix}"
        if candidate.is_file():
            return candidate
    bundled = sorted(p.stem for p in LAYOUT_DIR.glob("*") if p.suffix in (".yaml", ".yml", ".json"))
    raise LayoutError(f"layout {text!r} is not known; allowed: {', '.join(bundled)} or a path to a .yaml/.json file")


def load_layout(name_or_path: str | Path) -> CarLayout:
    """Read and validate a layout file (YAML or JSON, by suffix)."""
    path = layout_path(name_or_path)
    if not path.is_file():
        raise LayoutError(f"layout file {path} does not exist")
    try:
        text = path.read_text()
        data = json.loads(text) if path.suffix == ".json" else yaml.safe_load(text)
    except (OSError, json.JSONDecodeError, yaml.YAMLError) as exc:
        # YAML errors span several lines (context, caret); the CLI prints one line, so fold them
        raise LayoutError(f"layout {path}: cannot be parsed ({' '.join(str(exc).split())})") from exc
    return parse_layout(data, str(path), default_name=path.stem)
