"""Supervised training and evaluation of the perception classifiers: Adam, cross-entropy on logits.

Inputs stay uint8 until a batch is drawn (a 623-sample O_co set is 14 MB as bytes, 4× that as floats).
Convolutions run in channels-last layout, which was about 1.6× faster for CNN2 on this CPU.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

Preprocess = Callable[[torch.Tensor], torch.Tensor]
Augment = Callable[[torch.Tensor, torch.Generator], torch.Tensor]


@dataclass
class TrainResult:
    epoch_loss: list[float] = field(default_factory=list)
    epoch_accuracy: list[float] = field(default_factory=list)
    seconds: float = 0.0


def train_classifier(model: nn.Module, inputs: torch.Tensor, labels: torch.Tensor, preprocess: Preprocess, *,
                     epochs: int, lr: float, batch_size: int, seed: int, augment: Augment | None = None
                     ) -> TrainResult:
    """Train in place for ``epochs`` passes in a seeded shuffled order (``augment`` applied to each batch, drawing
    from the same seeded generator); returns per-epoch mean loss and accuracy."""
    gen = torch.Generator().manual_seed(seed)
    model.to(memory_format=torch.channels_last).train()
    opt = torch.optim.Adam(model.parameters(), lr=lr)
    result, n, t0 = TrainResult(), len(labels), time.perf_counter()
    for _ in range(epochs):
        order = torch.randperm(n, generator=gen)
        loss_sum, correct = 0.0, 0
        for start in range(0, n, batch_size):
            idx = order[start:start + batch_size]
            x = preprocess(inputs[idx])
            if augment is not None:
                x = augment(x, gen)
            x = x.contiguous(memory_format=torch.channels_last)
            y = labels[idx]
            logits = model(x)
            loss = F.cross_entropy(logits, y)
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            loss_sum += loss.item() * len(idx)
            correct += int((logits.argmax(1) == y).sum())
        result.epoch_loss.append(loss_sum / n)
        result.epoch_accuracy.append(correct / n)
    result.seconds = time.perf_counter() - t0
    model.eval()
    return result


@torch.no_grad()
def logits_of(model: nn.Module, inputs: torch.Tensor, preprocess: Preprocess, batch_size: int = 64) -> torch.Tensor:
    """Logits of every input, in eval mode and batches."""
    model.eval()
    out = [model(preprocess(inputs[i:i + batch_size]).contiguous(memory_format=torch.channels_last))
           for i in range(0, len(inputs), batch_size)]
    return torch.cat(out)


def confusion_matrix(truth: np.ndarray, predicted: np.ndarray, n_classes: int) -> np.ndarray:
    """Counts, rows = true class, columns = predicted class."""
    matrix = np.zeros((n_classes, n_classes), dtype=np.int64)
    np.add.at(matrix, (np.asarray(truth), np.asarray(predicted)), 1)
    return matrix


def evaluate(model: nn.Module, inputs: torch.Tensor, labels: torch.Tensor, preprocess: Preprocess,
             n_classes: int) -> dict:
    """Accuracy, mean cross-entropy and confusion matrix on a held-out set."""
    logits = logits_of(model, inputs, preprocess)
    matrix = confusion_matrix(labels.numpy(), logits.argmax(1).numpy(), n_classes)
    return {"accuracy": float(np.trace(matrix) / max(matrix.sum(), 1)),
            "loss": float(F.cross_entropy(logits, labels)), "confusion": matrix.tolist(), "n": int(len(labels))}
