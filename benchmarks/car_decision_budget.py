"""A full car decision (3 views → O_co → CNN2 → collision-case vector → actor) against the 2 ms / 1 MB target.

    python benchmarks/car_decision_budget.py --cnn2 <perception dir>/cnn2.pt --actor <tri-fold phase ckpt> \
        --data <perception dir with datasets/cnn2_test.npz> [--decisions 1000]

For the float32 nets and for dynamic int8 Linear layers (CNN2's fc layers and the actor): held-out CNN2 accuracy,
bytes of weights of CNN2 + actor, and median / p99 latency of one decision on one thread. The paper's CNN2 takes
150 × 150 inputs; a CNN2 trained at a smaller ``perception.cnn2.input_size`` (e.g. 32 × 32) is the variant that
can meet the budget.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

import numpy as np
import torch
from torch import nn

from nrnh_torchrl.core.checkpoint import load_checkpoint
from nrnh_torchrl.export.car import mlp_from_state_dict
from nrnh_torchrl.export.quantize import quantized_actor, state_dict_bytes
from nrnh_torchrl.models.cnn import load_model
from nrnh_torchrl.nrnh.perception.data import load_dataset
from nrnh_torchrl.nrnh.vision import concat_views


class Decision(nn.Module):
    """Views (uint8 [3, H, W]) + distance → action, as the robot runs it when its front is blocked."""

    def __init__(self, cnn2: nn.Module, actor: nn.Module, size: tuple[int, int]) -> None:
        super().__init__()
        self.cnn2, self.actor, self.size = cnn2, actor, size

    def forward(self, views: torch.Tensor, distance: torch.Tensor) -> torch.Tensor:
        probs = torch.softmax(self.cnn2(concat_views(views.unsqueeze(0), self.size)), dim=-1)
        case = torch.zeros(1, 5)
        case[0, 1 + int(probs.argmax())] = 1.0
        return self.actor(torch.cat([distance.reshape(1, 1), case], dim=-1))


def _latency(fn: object, n: int) -> tuple[float, float]:
    for _ in range(20):
        fn()
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times), 1e3 * float(np.percentile(times, 99))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cnn2", type=Path, required=True)
    ap.add_argument("--actor", type=Path, required=True)
    ap.add_argument("--data", type=Path, required=True)
    ap.add_argument("--decisions", type=int, default=1000)
    args = ap.parse_args()
    torch.set_num_threads(1)
    cnn2, record = load_model(args.cnn2)
    size = tuple(record["input_size"])
    actor = mlp_from_state_dict(load_checkpoint(args.actor)["nets"]["actor"])
    data = load_dataset(args.data / "datasets" / "cnn2_test.npz")
    views, labels = torch.from_numpy(data["views"]), torch.from_numpy(data["label"])
    print(f"CNN2 input {size[0]}x{size[1]}, held-out n={len(labels)}; load average {os.getloadavg()}")
    print("| nets | CNN2 held-out accuracy | CNN2 + actor weights | decision median ms | p99 ms |")
    print("|---|---|---|---|---|")
    variants = (("float32", cnn2, actor), ("int8 (dynamic Linear)", quantized_actor(cnn2), quantized_actor(actor)))
    for name, c, a in variants:
        with torch.inference_mode():
            acc = float((c(concat_views(views, size)).argmax(-1) == labels).float().mean())
            decision = Decision(c, a, size)
            med, p99 = _latency(lambda d=decision: d(views[0], torch.tensor(0.2)), args.decisions)
        kb = (state_dict_bytes(c) + state_dict_bytes(a)) / 1e3
        print(f"| {name} | {100 * acc:.2f} % | {kb:.0f} KB | {med:.3f} | {p99:.3f} |")


if __name__ == "__main__":
    main()
