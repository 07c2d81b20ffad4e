"""Image preprocessing shared by the perception training and the TorchRL transforms, so both see the same input.

Views come from the car env as uint8 (…, 3, H, W), ordered [left, front, right]. O_co (paper §2.1) is the three
placed side by side, (…, 1, H, 3W), then area-resized to CNN2's input (150 × 150 by default, Table 2).
"""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch.nn import functional as F


def to_unit(images: torch.Tensor) -> torch.Tensor:
    """uint8 [0, 255] → float32 [0, 1]; float input is taken as already scaled."""
    return images.to(torch.float32) / 255.0 if images.dtype == torch.uint8 else images.to(torch.float32)


def concat_views(views: torch.Tensor, size: Sequence[int] | None = (150, 150)) -> torch.Tensor:
    """(…, 3, H, W) views → O_co (…, 1, h, w) float in [0, 1]; ``size=None`` keeps (H, 3W)."""
    if views.dim() < 3 or views.shape[-3] != 3:
        raise ValueError(f"views of shape {tuple(views.shape)} are invalid; allowed: (..., 3, H, W)")
    batch = views.shape[:-3]
    x = to_unit(views).reshape(-1, *views.shape[-3:])
    x = torch.cat(x.unbind(dim=1), dim=-1).unsqueeze(1)  # (N, 1, H, 3W)
    if size is not None and tuple(x.shape[-2:]) != tuple(size):
        x = F.interpolate(x, size=tuple(int(s) for s in size), mode="area")
    return x.reshape(*batch, *x.shape[1:])


def single_views(views: torch.Tensor, size: Sequence[int] | None = None) -> torch.Tensor:
    """Images (…, H, W) → (…, 1, h, w) float in [0, 1]: CNN1's input, one image per view ((…, 3, 1, h, w) for
    a (…, 3, H, W) stack of views)."""
    x = to_unit(views)
    batch = x.shape[:-2]
    x = x.reshape(-1, 1, *x.shape[-2:])
    if size is not None and tuple(x.shape[-2:]) != tuple(size):
        x = F.interpolate(x, size=tuple(int(s) for s in size), mode="area")
    return x.reshape(*batch, *x.shape[1:])


def jitter(images: torch.Tensor, generator: torch.Generator, flip: bool = True, gain: float = 0.2,
           bias: float = 0.1) -> torch.Tensor:
    """Training augmentation of (N, 1, h, w) images in [0, 1]: random horizontal flip (a target is a target
    mirrored) and per-image brightness gain ×U(1 − gain, 1 + gain) and offset U(−bias, bias)."""
    n = images.shape[0]
    x = images.clone()
    if flip:
        mirrored = torch.rand(n, generator=generator) < 0.5
        x[mirrored] = x[mirrored].flip(-1)
    g = 1.0 + gain * (2.0 * torch.rand(n, 1, 1, 1, generator=generator) - 1.0)
    b = bias * (2.0 * torch.rand(n, 1, 1, 1, generator=generator) - 1.0)
    return (x * g + b).clamp(0.0, 1.0)
