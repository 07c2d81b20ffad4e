"""Multiply-add count of one forward pass, for the compute-efficiency study (small robots: FLOPs per decision).

Counts the layers that dominate these networks — ``nn.Linear`` (2·in·out per sample) and ``nn.Conv2d``
(2·(C_in/groups)·k_h·k_w per output element) — with forward hooks on one real forward pass, so shapes that
depend on the input (a CNN's flattened size) come out right. Activations, pooling and biases are ignored
(under 1 % of these networks' count); a FLOP is one multiply or one add.
"""

from __future__ import annotations

from collections.abc import Callable

import torch
from torch import nn


def count_flops(module: nn.Module, run: Callable[[], object]) -> int:
    """FLOPs of the Linear / Conv2d layers of ``module`` during ``run()`` (one call; batch included)."""
    total = 0

    def linear(m: nn.Linear, inputs: tuple, out: torch.Tensor) -> None:
        nonlocal total
        total += 2 * m.in_features * m.out_features * (out.numel() // m.out_features)

    def conv(m: nn.Conv2d, inputs: tuple, out: torch.Tensor) -> None:
        nonlocal total
        kh, kw = m.kernel_size
        total += 2 * (m.in_channels // m.groups) * kh * kw * out.numel()

    hooks = [m.register_forward_hook(linear) for m in module.modules() if isinstance(m, nn.Linear)]
    hooks += [m.register_forward_hook(conv) for m in module.modules() if isinstance(m, nn.Conv2d)]
    try:
        with torch.no_grad():
            run()
    finally:
        for h in hooks:
            h.remove()
    return total
