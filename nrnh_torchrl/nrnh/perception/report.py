"""What the perception job leaves behind: JSON metrics, confusion-matrix and loss plots, a printed table.

Plots use matplotlib's file-only Agg backend (no display needed). JSON files are written atomically.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

CNN2_CLASSES = ("C_c=1 [0 1 0]", "C_c=2 [0 1 1]", "C_c=3 [1 1 0]", "C_c=4 [1 1 1]")
CNN1_CLASSES = ("no target", "target")
TARGETS = {"cnn2": 0.90, "cnn1": 0.95}


def write_json(path: Path, obj: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w") as fh:
        json.dump(obj, fh, indent=2)
        fh.write("\n")
    os.replace(tmp, path)


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot

    return pyplot


def confusion_png(matrix: Sequence[Sequence[int]], classes: Sequence[str], title: str, path: Path) -> None:
    """Counts with row-normalised shading (rows = true class)."""
    plt = _pyplot()
    m = np.asarray(matrix)
    shade = m / np.maximum(m.sum(axis=1, keepdims=True), 1)
    fig, ax = plt.subplots(figsize=(1.6 + 1.1 * len(classes), 1.2 + 1.0 * len(classes)))
    ax.imshow(shade, cmap="Blues", vmin=0.0, vmax=1.0)
    for (i, j), count in np.ndenumerate(m):
        ax.text(j, i, str(count), ha="center", va="center", color="white" if shade[i, j] > 0.5 else "black")
    ax.set_xticks(range(len(classes)), classes, rotation=30, ha="right")
    ax.set_yticks(range(len(classes)), classes)
    ax.set_xlabel("predicted")
    ax.set_ylabel("true")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def curves_png(histories: Mapping[str, Sequence[float]], path: Path, ylabel: str = "training loss") -> None:
    """One line per named per-epoch series."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 4))
    for name, values in histories.items():
        ax.plot(range(1, len(values) + 1), values, label=name)
    ax.set_xlabel("epoch")
    ax.set_ylabel(ylabel)
    ax.set_yscale("log")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def size_sweep_png(rows: Sequence[Mapping[str, float]], path: Path) -> None:
    """CNN2's final training loss and held-out accuracy against the database size η (paper §2.2, Fig. 3)."""
    plt = _pyplot()
    sizes = [r["size"] for r in rows]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(sizes, [r["train_loss"] for r in rows], "o-", label="final training loss")
    ax.plot(sizes, [r["test_loss"] for r in rows], "s--", label="held-out loss")
    ax.axhline(1.0, color="gray", lw=0.8, ls=":")
    ax.set_xlabel("database size η")
    ax.set_ylabel("cross-entropy")
    ax.set_yscale("log")
    acc = ax.twinx()
    acc.plot(sizes, [100 * r["test_accuracy"] for r in rows], "^-", color="tab:green", label="held-out accuracy")
    acc.set_ylabel("held-out accuracy (%)")
    lines = ax.get_legend_handles_labels()[0] + acc.get_legend_handles_labels()[0]
    ax.legend(lines, [line.get_label() for line in lines], loc="center right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def results_table(metrics: Mapping[str, Any]) -> str:
    """A short fixed-width table of both networks and the CNN2 size sweep."""
    lines = [f"perception  env={metrics['env']}  seed={metrics['seed']}",
             f"{'net':<5} {'task':<22} {'train':>6} {'test':>5} {'params':>10} {'epochs':>6} {'train loss':>10} "
             f"{'test acc':>9} {'goal':>6} {'time s':>7}"]
    for key, task in (("cnn2", "collision case (4)"), ("cnn1", "target / no target")):
        m = metrics[key]
        lines.append(
            f"{key.upper():<5} {task:<22} {m['train_size']:>6} {m['test']['n']:>5} {m['parameters']:>10,} "
            f"{m['epochs']:>6} {m['final_train_loss']:>10.4f} {100 * m['test']['accuracy']:>8.1f}% "
            f"{100 * TARGETS[key]:>5.0f}% {m['train_seconds']:>7.0f}"
        )
    if metrics.get("size_sweep"):
        lines.append("CNN2 vs database size: " + ", ".join(
            f"η={r['size']}: loss {r['train_loss']:.3f} / acc {100 * r['test_accuracy']:.1f}%"
            for r in metrics["size_sweep"]))
    return "\n".join(lines)
