"""The algorithm registry and the action-space compatibility check."""

from __future__ import annotations

from collections.abc import Mapping

import torch
from torchrl.envs import EnvBase

from nrnh_torchrl.algorithms.base import AlgorithmParts
from nrnh_torchrl.core.device import CPU, DeviceView, misplaced
from nrnh_torchrl.core.envs import action_kind
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.registry import Registry

ALGORITHMS: Registry = Registry("algo")


def build_algorithm(algo_cfg: Mapping, env: EnvBase, device: torch.device = CPU) -> AlgorithmParts:
    """Build the named algorithm on ``device``, refusing an env whose action space it cannot drive.

    Off the CPU, the builder runs under ``torch.device(device)`` on a :class:`DeviceView` of the env, so that every
    network, loss buffer and exploration module is created there before the loss module reads its parameters (the
    fused losses and the target updates hold on to the tensors they were built with; moving modules afterwards
    would leave them behind). A module left elsewhere is refused rather than trained across devices.
    """
    builder = ALGORITHMS.get(algo_cfg["name"])
    kind = action_kind(env)
    supported = getattr(builder, "action_spaces", ("continuous",))
    if kind not in supported:
        raise ConfigError(
            f"algo={algo_cfg['name']!r} cannot drive a {kind} action space; it supports: {', '.join(supported)}"
        )
    device = torch.device(device)
    if device.type == "cpu":
        return builder(algo_cfg, env)
    with torch.device(device):
        parts = builder(algo_cfg, DeviceView(env, device))
    left = misplaced(device, parts.loss, parts.explore_policy, parts.eval_policy, *parts.extra_modules.values())
    if left:
        raise ConfigError(f"algo={algo_cfg['name']!r} cannot run on device={device}: " + "; ".join(left[:3]))
    return parts
