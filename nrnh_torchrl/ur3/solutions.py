"""The best solution of a UR3 training run, read from the env's episode log (``env.params.episode_log``).

An episode's solution is its TCP path from the start P_i up to the first point of its smallest accuracy error δ
(eq. 11) — the point taken as P_t; later steps only hover. The best episode has the smallest δ, then the fewest
points, then comes first. Points outside A_search (the last point of an episode that left it) do not count.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class Solution:
    episode: int  # 1-based training episode
    wall_s: float  # seconds from the training env's creation to the end of that episode
    points: int  # path points from P_i to P_t, both included
    delta_pct: float
    path: np.ndarray  # (points, 3) TCP positions, metres
    target: np.ndarray


def read_episodes(path: Path) -> list[dict]:
    """The episode records of one env, in order; an empty list if it wrote none."""
    path = Path(path)
    if not path.is_file():
        return []
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def episode_solution(record: dict) -> Solution | None:
    delta = np.asarray(record["delta_pct"], dtype=float)
    if record.get("out_of_bounds"):
        delta = delta[:-1]
    if delta.size < 2:  # only the start point remains
        return None
    best = int(np.argmin(delta[1:])) + 1
    return Solution(
        episode=int(record["episode"]),
        wall_s=float(record["wall_s"]),
        points=best + 1,
        delta_pct=float(delta[best]),
        path=np.asarray(record["path"], dtype=float)[: best + 1],
        target=np.asarray(record["target"], dtype=float),
    )


def best_solution(records: list[dict]) -> Solution | None:
    """The training episode with the smallest δ (ties: fewer points, then the earlier episode)."""
    solutions = [s for s in map(episode_solution, records) if s is not None]
    if not solutions:
        return None
    return min(solutions, key=lambda s: (round(s.delta_pct, 6), s.points, s.episode))
