"""UR3 paper Figs. 5–6: mean cumulative reward and Euclidean error against training episodes, per method.

Read from the env's episode logs (``env.params.episode_log``): per episode its return and the TCP's final distance
to the target. The curves average over every run of a method (seeds, and targets when the table draws several),
with the 95 % interval of that mean (normal approximation over runs), after a moving average over ``window``
episodes. ``learning_curves.csv`` keeps the plotted numbers; ``fig5_reward.png`` and ``fig6_error.png`` draw them.
"""

from __future__ import annotations

import csv
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from nrnh_torchrl.ur3.solutions import read_episodes
from nrnh_torchrl.ur3.table3_report import LABELS

WINDOW = 10


def episode_series(log: Path) -> tuple[np.ndarray, np.ndarray]:
    """(return, final Euclidean error in metres) of each episode of one run's log."""
    records = read_episodes(log)
    returns = np.array([float(r["return"]) for r in records])
    errors = np.array([float(np.linalg.norm(np.asarray(r["path"][-1]) - np.asarray(r["target"]))) for r in records])
    return returns, errors


def _smooth(x: np.ndarray, window: int) -> np.ndarray:
    if window <= 1 or x.size < window:
        return x
    kernel = np.ones(window) / window
    head = np.cumsum(x[: window - 1]) / np.arange(1, window)  # the first episodes: the mean so far
    return np.concatenate([head, np.convolve(x, kernel, mode="valid")])


def learning_curves(logs: Mapping[str, Sequence[Path]], window: int = WINDOW) -> dict[str, dict[str, np.ndarray]]:
    """Per method: episode index, mean and 95 % interval of the smoothed return and error over its runs (the
    runs cut to the shortest one, so every point averages all of them)."""
    out = {}
    for method, paths in logs.items():
        series = [episode_series(p) for p in paths]
        series = [s for s in series if s[0].size]
        if not series:
            continue
        n = min(s[0].size for s in series)
        curves = {"episode": np.arange(1, n + 1), "runs": np.full(n, len(series))}
        for k, name in enumerate(("return", "error")):
            runs = np.stack([_smooth(s[k][:n], window) for s in series])
            mean = runs.mean(axis=0)
            half = 1.96 * runs.std(axis=0, ddof=1) / np.sqrt(len(series)) if len(series) > 1 else np.zeros(n)
            curves[f"{name}_mean"], curves[f"{name}_lo"], curves[f"{name}_hi"] = mean, mean - half, mean + half
        out[method] = curves
    return out


def write_learning_curves(out_dir: Path, logs: Mapping[str, Sequence[Path]], window: int = WINDOW) -> list[Path]:
    """``learning_curves.csv``, ``fig5_reward.png`` and ``fig6_error.png`` in ``out_dir``."""
    curves = learning_curves(logs, window)
    out_dir = Path(out_dir)
    table = out_dir / "learning_curves.csv"
    keys = ("episode", "runs", "return_mean", "return_lo", "return_hi", "error_mean", "error_lo", "error_hi")
    with open(table, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["method", *keys])
        for method, c in curves.items():
            for i in range(c["episode"].size):
                writer.writerow([method, *(f"{c[k][i]:.6g}" for k in keys)])
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    paths = [table]
    for name, ylabel, fig_name in (("return", "cumulative reward per episode", "fig5_reward.png"),
                                   ("error", "Euclidean error at episode end (m)", "fig6_error.png")):
        fig, ax = plt.subplots(figsize=(7, 4))
        for method, c in curves.items():
            label = f"{LABELS.get(method, method)} ({int(c['runs'][0])} runs)"
            ax.plot(c["episode"], c[f"{name}_mean"], lw=1.5, label=label)
            ax.fill_between(c["episode"], c[f"{name}_lo"], c[f"{name}_hi"], alpha=0.2)
        ax.set_xlabel("training episode")
        ax.set_ylabel(ylabel)
        ax.set_title(f"UR3: mean {ylabel.split(' (')[0]} over runs ({window}-episode moving average, 95 % interval)",
                     fontsize=9)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(out_dir / fig_name, dpi=110)
        plt.close(fig)
        paths.append(out_dir / fig_name)
    return paths
