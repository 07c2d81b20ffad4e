"""``train.failed_scene_replay``: switch on the env's failed-scene replay (envs/sim/scene_replay.py) for training.

Only the training env replays scenes: evaluation envs are built without it, so every reported rate is over
scenes drawn afresh. With ``prob: 0`` (the default) nothing is enabled and the scene stream is the thesis's.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from torchrl.envs import EnvBase

from envs.sim.scene_replay import SceneReplay
from nrnh_torchrl.core.envs import gym_unwrapped
from nrnh_torchrl.core.errors import ConfigError

KEYS = ("prob", "max_replays", "capacity")


def scene_replay_settings(train_cfg: Mapping) -> dict[str, Any] | None:
    """The checked settings, or None when replay is off (missing, or ``prob: 0``)."""
    settings = train_cfg.get("failed_scene_replay")
    if settings is None:
        return None
    unknown = sorted(set(settings) - set(KEYS))
    if unknown:
        raise ConfigError(f"train.failed_scene_replay has unknown keys {unknown}; allowed: {list(KEYS)}")
    missing = [k for k in KEYS if k not in settings]
    if missing:
        raise ConfigError(f"train.failed_scene_replay lacks {missing}; it needs all of {list(KEYS)}")
    settings = {k: settings[k] for k in KEYS}
    try:
        SceneReplay(**settings)  # validates every value, naming the bad one
    except ValueError as exc:
        raise ConfigError(f"train.{exc}") from None
    return settings if settings["prob"] > 0 else None


def enable_scene_replay(env: EnvBase, settings: Mapping[str, Any] | None) -> SceneReplay | None:
    """Turn it on in ``env``'s gymnasium env; a clear error for envs that cannot replay scenes."""
    if settings is None:
        return None
    base = gym_unwrapped(env)
    enable = getattr(base, "enable_scene_replay", None)
    if enable is None:
        raise ConfigError(f"train.failed_scene_replay.prob={settings['prob']} needs an env that can replay its "
                          f"scenes; {type(base).__name__} cannot (allowed: SphereNav envs, or prob=0)")
    return enable(**settings)


def replaying_env(factory: Callable[[], EnvBase], settings: Mapping[str, Any] | None) -> EnvBase:
    """``factory()`` with scene replay on (picklable with ``functools.partial``, for the collection process)."""
    env = factory()
    enable_scene_replay(env, settings)
    return env
