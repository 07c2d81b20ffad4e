"""Actuation perturbations: command delay, first-order lag, action noise and a scaled force limit."""

from __future__ import annotations

from collections import deque
from typing import Any

import numpy as np


class ContinuousActuation:
    """The action that reaches the motors, from the commanded one: ``delay_steps`` late (zeros before the first
    command arrives), lagging with time constant ``lag_s`` (applied += dt / (lag_s + dt) · (command − applied)),
    plus Gaussian noise of σ ``noise``, clipped to [-1, 1]. The force limit scale is the env's to apply."""

    def __init__(self, *, dim: int, dt: float, delay_steps: int = 0, lag_s: float = 0.0,
                 noise: float = 0.0) -> None:
        self.dim, self.delay_steps, self.noise = dim, delay_steps, noise
        self._alpha = dt / (lag_s + dt) if lag_s > 0.0 else 1.0
        self._queue: deque[np.ndarray] = deque()
        self._applied = np.zeros(dim)

    def start(self) -> None:
        self._queue = deque(np.zeros(self.dim) for _ in range(self.delay_steps))
        self._applied = np.zeros(self.dim)

    def __call__(self, command: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        action = np.asarray(command, dtype=np.float64)
        if self.delay_steps:
            self._queue.append(action)
            action = self._queue.popleft()
        if self._alpha < 1.0:
            self._applied = self._applied + self._alpha * (action - self._applied)
            action = self._applied
        if self.noise > 0.0:
            action = action + self.noise * rng.standard_normal(self.dim)
        return np.clip(action, -1.0, 1.0)


class DelayedCommands:
    """Discrete commands taking effect ``delay_steps`` steps late; None (do nothing) before the first arrives."""

    def __init__(self, delay_steps: int) -> None:
        self.delay_steps = delay_steps
        self._queue: deque[Any] = deque()

    def start(self) -> None:
        self._queue = deque([None] * self.delay_steps)

    def __call__(self, command: Any) -> Any:
        if not self.delay_steps:
            return command
        self._queue.append(command)
        return self._queue.popleft()
