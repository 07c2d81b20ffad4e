"""The two perception networks of NRNH-AR, in plain torch (torchvision does not load beside this torch).

CNN2 (paper Table 2) maps the concatenated observation O_co (1 × 150 × 150) to the logits of the four collision
cases. Table 2 gives no activation for the convolutions; ReLU is used after each, applied after its max-pool (ReLU
and max commute, so this is the same function on a 4× smaller tensor). Convolutions are unpadded ("valid"), so
150 → 148 → 74 → 73 → 36 and fc1 sees 36 · 36 · 64 = 82,944 features.

CNN1 is the target / no-target classifier. The paper transfer-learns MobileNetV3; no pretrained weights can be
downloaded here, so this is a MobileNetV3-small network (Howard et al. 2019, Table 2 of that paper: the same 11
inverted-residual blocks, squeeze-and-excitation, hard-swish, 576-channel last conv and 1024-unit head) written from
the architecture description, trained from scratch, with an optional local weights file (:func:`load_weights`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import torch
from torch import nn

# MobileNetV3-small blocks: kernel, expansion channels, output channels, squeeze-excite, hard-swish, stride.
MOBILENET_V3_SMALL = (
    (3, 16, 16, True, False, 2),
    (3, 72, 24, False, False, 2),
    (3, 88, 24, False, False, 1),
    (5, 96, 40, True, True, 2),
    (5, 240, 40, True, True, 1),
    (5, 240, 40, True, True, 1),
    (5, 120, 48, True, True, 1),
    (5, 144, 48, True, True, 1),
    (5, 288, 96, True, True, 2),
    (5, 576, 96, True, True, 1),
    (5, 576, 96, True, True, 1),
)
# Momentum 0.1 (PyTorch default): trained from scratch over a few hundred batches, the slow 0.01 of ImageNet
# training leaves the running statistics far from the data and eval-mode predictions collapse.
BN_EPS, BN_MOMENTUM = 1e-3, 0.1


class CNN2(nn.Module):
    """Collision-case classifier of Table 2: conv 3×3×32 → maxpool 2 → conv 2×2×64 → maxpool 2 → fc 120 → fc 4.

    Returns logits (train with cross-entropy; apply softmax only to read probabilities — the published code
    applied it twice).
    """

    def __init__(self, input_size: Sequence[int] = (150, 150), n_classes: int = 4) -> None:
        super().__init__()
        h, w = (int(v) for v in input_size)
        self.input_size = (h, w)
        self.features = nn.Sequential(
            nn.Conv2d(1, 32, 3), nn.MaxPool2d(2), nn.ReLU(), nn.Conv2d(32, 64, 2), nn.MaxPool2d(2), nn.ReLU(),
        )
        fh, fw = ((h - 2) // 2 - 1) // 2, ((w - 2) // 2 - 1) // 2
        if fh < 1 or fw < 1:
            raise ValueError(f"CNN2 input_size={list(input_size)} is too small; allowed: both sides >= 6")
        self.head = nn.Sequential(nn.Flatten(), nn.Linear(64 * fh * fw, 120), nn.ReLU(), nn.Linear(120, n_classes))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.head(self.features(x))


def _divisible(value: float, divisor: int = 8) -> int:
    """Round channels to a multiple of ``divisor`` without dropping more than 10 % (MobileNet convention)."""
    rounded = max(divisor, int(value + divisor / 2) // divisor * divisor)
    return rounded + divisor if rounded < 0.9 * value else rounded


def _conv_bn(c_in: int, c_out: int, kernel: int, stride: int = 1, groups: int = 1,
             act: type[nn.Module] | None = nn.Hardswish) -> nn.Sequential:
    layers = [nn.Conv2d(c_in, c_out, kernel, stride, (kernel - 1) // 2, groups=groups, bias=False),
              nn.BatchNorm2d(c_out, eps=BN_EPS, momentum=BN_MOMENTUM)]
    if act is not None:
        layers.append(act(inplace=True))
    return nn.Sequential(*layers)


class SqueezeExcite(nn.Module):
    """Channel attention: global average → 1×1 conv → ReLU → 1×1 conv → hard-sigmoid → scale."""

    def __init__(self, channels: int) -> None:
        super().__init__()
        squeezed = _divisible(channels / 4)
        self.fc1 = nn.Conv2d(channels, squeezed, 1)
        self.fc2 = nn.Conv2d(squeezed, channels, 1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        s = nn.functional.adaptive_avg_pool2d(x, 1)
        s = nn.functional.hardsigmoid(self.fc2(nn.functional.relu(self.fc1(s))))
        return x * s


class InvertedResidual(nn.Module):
    """Expand (1×1) → depthwise (k×k, stride) → optional SE → project (1×1, linear); residual when shapes match."""

    def __init__(self, c_in: int, kernel: int, expand: int, c_out: int, se: bool, hswish: bool, stride: int) -> None:
        super().__init__()
        act = nn.Hardswish if hswish else nn.ReLU
        layers: list[nn.Module] = []
        if expand != c_in:
            layers.append(_conv_bn(c_in, expand, 1, act=act))
        layers.append(_conv_bn(expand, expand, kernel, stride, groups=expand, act=act))
        if se:
            layers.append(SqueezeExcite(expand))
        layers.append(_conv_bn(expand, c_out, 1, act=None))
        self.block = nn.Sequential(*layers)
        self.residual = stride == 1 and c_in == c_out

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        y = self.block(x)
        return x + y if self.residual else y


class CNN1(nn.Module):
    """MobileNetV3-small-style target classifier; ``width`` scales every channel count (1.0 = the original)."""

    def __init__(self, in_channels: int = 1, n_classes: int = 2, width: float = 1.0, dropout: float = 0.2,
                 head_units: int = 1024) -> None:
        super().__init__()
        if not width > 0:
            raise ValueError(f"CNN1 width={width!r} is invalid; allowed: a number > 0")
        c = _divisible(16 * width)
        layers: list[nn.Module] = [_conv_bn(in_channels, c, 3, 2)]
        for kernel, expand, out, se, hswish, stride in MOBILENET_V3_SMALL:
            e, o = _divisible(expand * width), _divisible(out * width)
            layers.append(InvertedResidual(c, kernel, e, o, se, hswish, stride))
            c = o
        last = _divisible(576 * width)
        layers.append(_conv_bn(c, last, 1))
        self.features = nn.Sequential(*layers)
        self.classifier = nn.Sequential(nn.Linear(last, head_units), nn.Hardswish(inplace=True), nn.Dropout(dropout),
                                        nn.Linear(head_units, n_classes))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = nn.functional.adaptive_avg_pool2d(self.features(x), 1).flatten(1)
        return self.classifier(x)


def parameter_count(model: nn.Module) -> int:
    return sum(p.numel() for p in model.parameters())


def load_weights(model: nn.Module, path: str | Path) -> dict[str, list[str]]:
    """Load a local state dict (or a checkpoint with a ``state_dict`` entry) into ``model`` where shapes allow.

    A 3-channel first convolution is folded to the model's 1 gray channel by summing over colour (the response to a
    gray image is unchanged); tensors of another shape (e.g. a 1000-class head) are skipped. Returns the loaded and
    skipped key names, so a caller can report them.
    """
    state = torch.load(Path(path).expanduser(), map_location="cpu", weights_only=False)
    if isinstance(state, dict) and "state_dict" in state:
        state = state["state_dict"]
    if not isinstance(state, dict):
        raise ValueError(f"weights file {path} holds {type(state).__name__}; expected a state dict")
    own = model.state_dict()
    loaded, skipped = [], []
    for key, value in state.items():
        if key in own and value.dim() == 4 and own[key].dim() == 4 and value.shape[1] == 3 and own[key].shape[1] == 1:
            value = value.sum(dim=1, keepdim=True)
        if key in own and own[key].shape == value.shape:
            own[key] = value
            loaded.append(key)
        else:
            skipped.append(key)
    if not loaded:
        raise ValueError(f"weights file {path}: no tensor matches the model (skipped {len(skipped)} keys)")
    model.load_state_dict(own)
    return {"loaded": loaded, "skipped": skipped}


ARCHS: dict[str, type[nn.Module]] = {"cnn1": CNN1, "cnn2": CNN2}
RECORD_FORMAT = "nrnh-perception-1"


def build_model(arch: str, **kwargs: object) -> nn.Module:
    if arch not in ARCHS:
        raise ValueError(f"perception arch {arch!r} is not known; allowed: {', '.join(ARCHS)}")
    return ARCHS[arch](**kwargs)


def model_record(model: nn.Module, arch: str, kwargs: dict, input_size: Sequence[int], **extra: object) -> dict:
    """What a perception weights file holds: enough to rebuild the net and its preprocessing."""
    state = {k: v.detach().cpu().contiguous() for k, v in model.state_dict().items()}
    return {"format": RECORD_FORMAT, "arch": arch, "kwargs": dict(kwargs), "input_size": [int(s) for s in input_size],
            "state_dict": state, **extra}


def load_model(path: str | Path) -> tuple[nn.Module, dict]:
    """Rebuild a network saved by the perception job; returns (model in eval mode, its record)."""
    record = torch.load(Path(path).expanduser(), map_location="cpu", weights_only=False)
    if not isinstance(record, dict) or record.get("format") != RECORD_FORMAT:
        raise ValueError(f"{path} is not a perception weights file (format {RECORD_FORMAT})")
    model = build_model(record["arch"], **record["kwargs"])
    model.load_state_dict(record["state_dict"])
    return model.eval(), record
