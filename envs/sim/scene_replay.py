"""Replay the scenes of failed training episodes: more practice where the policy fails, on the same layouts.

Why: at 150k frames the stage-1 agent's fresh-episode failures concentrate on a few scenes (each with a box
across the straight start-goal line; ``nrnh_torchrl/studies/hard_episodes.py``), which a uniform draw of
scenes shows rarely. Prioritised
level replay (Jiang et al., 2021) trains more often on the levels an agent does badly on; this is its simplest
form: with probability ``prob`` a reset replays a scene whose episode failed, until it is solved or has been
replayed ``max_replays`` times. Not in the thesis; off unless a training config asks for it, and never on an
evaluation env.

A scene is stored as the state of the env's generator just before the scene was drawn, so the replay is the
same layout, obstacle motion and start, and the stored item is a few hundred bytes. After a replay the generator
continues its own stream where it left off.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np

T = TypeVar("T")


class SceneReplay:
    """A queue of failed scenes (generator states) and the rule for when a reset replays one."""

    def __init__(self, prob: float, max_replays: int, capacity: int) -> None:
        for name, value, ok, allowed in (
            ("prob", prob, isinstance(prob, int | float) and not isinstance(prob, bool) and 0.0 <= prob <= 1.0,
             "a number in [0, 1]"),
            ("max_replays", max_replays, _positive_int(max_replays), "an integer >= 1"),
            ("capacity", capacity, _positive_int(capacity), "an integer >= 1"),
        ):
            if not ok:
                raise ValueError(f"failed_scene_replay.{name}={value!r} is invalid; allowed: {allowed}")
        self.prob, self.max_replays, self.capacity = float(prob), int(max_replays), int(capacity)
        # (generator state before the scene was drawn, times it has been replayed); oldest first
        self._queue: deque[tuple[dict, int]] = deque()
        self._current: tuple[dict, int] | None = None
        self.replayed = 0

    def __len__(self) -> int:
        return len(self._queue)

    def draw(self, rng: np.random.Generator, sample: Callable[[], T]) -> T:
        """Run ``sample`` (which draws a scene from ``rng``) on a stored failed scene or on ``rng``'s own stream.

        The coin is only tossed when something is queued and 0 < prob < 1, so prob 0 or an empty queue leaves
        the stream untouched.
        """
        replay = bool(self._queue) and self.prob > 0.0 and (self.prob >= 1.0 or float(rng.random()) < self.prob)
        if not replay:
            self._current = (rng.bit_generator.state, 0)
            return sample()
        state, count = self._queue.popleft()
        resume = rng.bit_generator.state
        rng.bit_generator.state = state
        try:
            return sample()
        finally:
            rng.bit_generator.state = resume
            self._current = (state, count)
            self.replayed += 1

    def episode_end(self, success: bool) -> None:
        """Queue the episode's scene if it failed and may still be replayed (the oldest goes when full)."""
        current, self._current = self._current, None
        if current is None or success or current[1] >= self.max_replays:
            return
        if len(self._queue) >= self.capacity:
            self._queue.popleft()
        self._queue.append((current[0], current[1] + 1))

    def state_dict(self) -> dict[str, Any]:
        return {"queue": list(self._queue), "current": self._current, "replayed": self.replayed}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self._queue = deque((s, int(c)) for s, c in state["queue"])
        current = state["current"]
        self._current = None if current is None else (current[0], int(current[1]))
        self.replayed = int(state["replayed"])


def _positive_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= 1
