"""FLOP counting against hand-computed counts."""

import torch
from torch import nn

from nrnh_torchrl.models.flops import count_flops


def test_mlp_and_conv_flops_match_hand_counts():
    mlp = nn.Sequential(nn.Linear(10, 32), nn.ReLU(), nn.Linear(32, 1))
    assert count_flops(mlp, lambda: mlp(torch.zeros(1, 10))) == 2 * (10 * 32 + 32 * 1)
    assert count_flops(mlp, lambda: mlp(torch.zeros(4, 10))) == 4 * 2 * (10 * 32 + 32 * 1)
    cnn = nn.Sequential(nn.Conv2d(1, 8, 3), nn.MaxPool2d(2), nn.Flatten(), nn.Linear(8 * 3 * 3, 4))
    # 8x8 input -> conv 6x6x8 -> pool 3x3x8 -> fc 72 -> 4
    assert count_flops(cnn, lambda: cnn(torch.zeros(1, 1, 8, 8))) == 2 * 1 * 9 * (6 * 6 * 8) + 2 * 72 * 4
    assert not mlp[0]._forward_hooks  # hooks removed
