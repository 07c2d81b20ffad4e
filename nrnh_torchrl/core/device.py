"""Where the learner runs: ``device=cpu | cuda | cuda:N | auto``.

The envs always step on the CPU (PyBullet). On a GPU device the networks, losses, optimiser states and the replay
buffer live on the GPU, and so does replay sampling; the collector acts with a twin of the policy built on the CPU
(its specs and action bounds too), which ``update_policy_weights_(<learner weights>)`` refreshes after every batch,
so a decision costs no host-device round trip. Checkpoints load onto the device the resuming command names.
"""

from __future__ import annotations

from typing import Any

import torch
from tensordict import TensorDictBase
from torch import nn
from torchrl.data import TensorSpec

from nrnh_torchrl.core.errors import ConfigError

CPU = torch.device("cpu")
DEVICE_ALLOWED = "cpu, cuda, cuda:<index> or auto"


def resolve_device(spec: Any) -> torch.device:
    """The ``device`` config value as a torch device; ``auto`` is the first CUDA GPU where torch sees one, else the
    CPU. A CUDA device that torch cannot see is refused in one line."""
    if isinstance(spec, torch.device):
        spec = str(spec)
    if not isinstance(spec, str):
        raise ConfigError(f"device={spec!r} is invalid; allowed: {DEVICE_ALLOWED}")
    if spec == "auto":
        return torch.device("cuda") if torch.cuda.is_available() else CPU
    if spec == "cpu":
        return CPU
    kind, _, index = spec.partition(":")
    if kind != "cuda" or (index and not index.isdigit()):
        raise ConfigError(f"device={spec!r} is invalid; allowed: {DEVICE_ALLOWED}")
    if not torch.cuda.is_available():
        raise ConfigError(f"device={spec!r}: torch sees no CUDA GPU on this machine "
                          "(torch.cuda.is_available() is false); run on the CPU with device=cpu")
    if index and int(index) >= torch.cuda.device_count():
        raise ConfigError(f"device={spec!r}: torch sees {torch.cuda.device_count()} CUDA GPU(s) "
                          f"(indices 0-{torch.cuda.device_count() - 1}); pick one of them or device=cpu")
    return torch.device(spec)


def module_device(module: nn.Module) -> torch.device:
    """The device of a module's first parameter (or buffer); the CPU for a module with neither."""
    for tensor in (*module.parameters(), *module.buffers()):
        return tensor.device
    return CPU


def misplaced(device: torch.device, *modules: nn.Module) -> list[str]:
    """Names of the parameters and buffers of ``modules`` that are not on ``device`` (empty when all are)."""
    out = []
    for k, module in enumerate(modules):
        for name, tensor in (*module.named_parameters(), *module.named_buffers()):
            if tensor.device.type != device.type or (device.index is not None and tensor.device != device):
                out.append(f"module {k}: {name} on {tensor.device}")
    return out


class DeviceView:
    """An env's specs and example data as seen from ``device``, for building networks and losses there.

    Algorithm builders read ``action_spec``, ``observation_spec`` and ``fake_tensordict()``; everything else is
    the env's own.
    """

    def __init__(self, env: Any, device: torch.device) -> None:
        self.env, self.device = env, device

    @property
    def action_spec(self) -> TensorSpec:
        return self.env.action_spec.to(self.device)

    @property
    def observation_spec(self) -> TensorSpec:
        return self.env.observation_spec.to(self.device)

    def fake_tensordict(self) -> TensorDictBase:
        return self.env.fake_tensordict().to(self.device)

    def __getattr__(self, name: str) -> Any:
        return getattr(self.env, name)
