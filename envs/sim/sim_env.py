"""What every PyBullet env here exposes the same way: its reward-term order, its physics client and the episode
guard (a step needs a live episode; a closed env says so)."""

from __future__ import annotations

from envs.sim.episode_guard import EpisodeGuard


class SimEnvMixin(EpisodeGuard):
    """Expects ``self._reward`` (a WeightedReward) and ``self._sim`` (a PhysicsClient)."""

    @property
    def reward_term_names(self) -> tuple[str, ...]:
        """Order of ``info['reward_terms']`` and ``info['episode_reward_terms']``."""
        return self._reward.names

    @property
    def physics_client_id(self) -> int:
        """The env's PyBullet client (for benchmarks and debugging; the env owns it)."""
        return self._sim.id
