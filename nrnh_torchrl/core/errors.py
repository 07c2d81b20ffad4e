"""Error types that reach the user as one clear line instead of a traceback."""

from collections.abc import Collection, Mapping
from typing import Any


class ConfigError(ValueError):
    """A configuration value is wrong; the message names the value and what is allowed."""


class CheckpointError(RuntimeError):
    """A checkpoint is missing, truncated, corrupt or incompatible with the current config."""


def known_keys(section: str, cfg: Mapping | None, allowed: Collection[str]) -> dict[str, Any]:
    """``cfg`` as a dict, or a ConfigError naming ``section``'s unknown keys and the allowed ones."""
    if cfg is not None and not isinstance(cfg, Mapping):
        # e.g. ``action_selection=critic`` for ``action_selection.kind=critic``: Hydra replaces the whole section
        raise ConfigError(f"{section}={cfg!r} is invalid; allowed: a mapping of {', '.join(allowed)}")
    cfg = dict(cfg or {})
    unknown = sorted(set(cfg) - set(allowed))
    if unknown:
        raise ConfigError(f"{section}: unknown key(s) {unknown}; allowed: {', '.join(allowed)}")
    return cfg
