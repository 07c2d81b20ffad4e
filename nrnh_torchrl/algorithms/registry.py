"""The algorithm registry and the action-space compatibility check."""

from __future__ import annotations

from collections.abc import Mapping

from torchrl.envs import EnvBase

from nrnh_torchrl.algorithms.base import AlgorithmParts
from nrnh_torchrl.core.envs import action_kind
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.registry import Registry

ALGORITHMS: Registry = Registry("algo")


def build_algorithm(algo_cfg: Mapping, env: EnvBase) -> AlgorithmParts:
    """Build the named algorithm, refusing an env whose action space it cannot drive."""
    builder = ALGORITHMS.get(algo_cfg["name"])
    kind = action_kind(env)
    supported = getattr(builder, "action_spaces", ("continuous",))
    if kind not in supported:
        raise ConfigError(
            f"algo={algo_cfg['name']!r} cannot drive a {kind} action space; it supports: {', '.join(supported)}"
        )
    return builder(algo_cfg, env)
