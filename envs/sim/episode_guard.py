"""Episode bookkeeping every env here shares: a step needs a live episode, and a closed env says so.

Gymnasium leaves stepping past the end of an episode undefined; silently carrying on would hand a learner
rewards from a finished episode (a SphereNav robot resting in a wall, a car that already saw the target). So a
step before the first ``reset()``, or after an episode ended (terminated or truncated), raises
``gymnasium.error.ResetNeeded``, and any call after ``close()`` raises ``ClosedEnvironmentError``, each naming the env
and what to do, instead of PyBullet's "Not connected to physics server".
"""

from __future__ import annotations

from gymnasium.error import ClosedEnvironmentError, ResetNeeded


class EpisodeGuard:
    """Call :meth:`_guard_reset` in ``reset``, :meth:`_guard_step` first in ``step``, :meth:`_end_step` with the step's
    flags, and :meth:`_guard_close` in ``close``."""

    _episode_live: bool = False
    _env_closed: bool = False

    def _guard_reset(self) -> None:
        if self._env_closed:
            raise ClosedEnvironmentError(f"{type(self).__name__} is closed; make a new env to reset it")
        self._episode_live = True

    def _guard_step(self) -> None:
        if self._env_closed:
            raise ClosedEnvironmentError(f"{type(self).__name__} is closed; make a new env to step it")
        if not self._episode_live:
            raise ResetNeeded(f"{type(self).__name__}.step() needs a live episode: call reset() first (before the "
                              "first step, and after an episode terminated or was truncated)")

    def _end_step(self, terminated: bool, truncated: bool) -> None:
        if terminated or truncated:
            self._episode_live = False

    def _guard_close(self) -> None:
        self._env_closed = True
        self._episode_live = False
