"""Figures of a suite's results (the thesis's Figures 16–23) and trajectories over the arena.

Success with Wilson interval bars per configuration, a heatmap of success by axis, one curve per stress
axis, warm-up before/after bars; the thesis's values are drawn beside ours as open markers.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle, Rectangle  # noqa: E402

from nrnh_torchrl.evaluation.trajectories import Trajectory, load_trajectories  # noqa: E402

OUTCOME_COLOURS = {"success": "tab:green", "collision": "tab:red", "timeout": "tab:orange"}


def _yerr(rows: Sequence[Mapping], key: str = "success") -> np.ndarray:
    rate = np.array([r[f"{key}_rate"] for r in rows])
    ci = np.array([r[f"{key}_ci"] for r in rows]).reshape(-1, 2)
    return np.vstack([rate - ci[:, 0], ci[:, 1] - rate])


def _save(fig: plt.Figure, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _thesis(rows: Sequence[Mapping], key: str) -> np.ndarray:
    return np.array([(r.get("thesis") or {}).get(key, np.nan) for r in rows], dtype=float)


def success_bars(rows: Sequence[Mapping], path: Path, title: str) -> Path:
    """Success per configuration with 95 % Wilson bars; thesis success as open circles."""
    fig, ax = plt.subplots(figsize=(max(5.0, 0.6 * len(rows) + 2), 3.6))
    x = np.arange(len(rows))
    ax.bar(x, [r["success_rate"] for r in rows], color="tab:blue", alpha=0.75, label="ours")
    ax.errorbar(x, [r["success_rate"] for r in rows], yerr=_yerr(rows), fmt="none", ecolor="k", capsize=3,
                label="95% Wilson")
    thesis = _thesis(rows, "success_rate")
    if np.isfinite(thesis).any():
        ax.plot(x, thesis, "o", mfc="none", mec="tab:red", label="thesis")
    ax.set_xticks(x, [r["id"] for r in rows], rotation=45, ha="right")
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("success rate")
    ax.set_title(title)
    ax.legend(loc="lower left", fontsize=8)
    return _save(fig, path)


def axis_heatmap(rows: Sequence[Mapping], path: Path, title: str) -> Path:
    """Success rate by axis (rows) and configuration within the axis (columns), annotated."""
    axes = list(dict.fromkeys(r["axis"] for r in rows))
    groups = [[r for r in rows if r["axis"] == a] for a in axes]
    width = max(len(g) for g in groups)
    grid = np.full((len(axes), width), np.nan)
    fig, ax = plt.subplots(figsize=(1.3 * width + 2.5, 0.6 * len(axes) + 1.5))
    for i, group in enumerate(groups):
        for j, r in enumerate(group):
            grid[i, j] = r["success_rate"]
            ax.text(j, i, f"{r['id']}\n{r['success_rate']:.2f}", ha="center", va="center", fontsize=7)
    image = ax.imshow(np.ma.masked_invalid(grid), cmap="RdYlGn", vmin=0, vmax=1, aspect="auto")
    ax.set_yticks(range(len(axes)), axes)
    ax.set_xticks([])
    ax.set_title(title)
    fig.colorbar(image, ax=ax, label="success rate")
    return _save(fig, path)


def stress_curves(rows: Sequence[Mapping], axes: Mapping[str, Mapping], path: Path) -> Path:
    """One panel per stress axis: success (with Wilson bars), collision and timeout against the swept value."""
    names = [a for a in axes if any(r["axis"] == a for r in rows)]
    fig, panels = plt.subplots(1, len(names), figsize=(3.2 * len(names), 3.2), squeeze=False)
    for ax, name in zip(panels[0], names, strict=True):
        group = sorted((r for r in rows if r["axis"] == name), key=lambda r: r["value"])
        x = [r["value"] for r in group]
        ax.errorbar(x, [r["success_rate"] for r in group], yerr=_yerr(group), marker="o", capsize=3, label="SR")
        ax.plot(x, [r["collision_rate"] for r in group], "s--", ms=4, label="CR")
        ax.plot(x, [r["timeout_rate"] for r in group], "^:", ms=4, label="timeout")
        ax.plot(x, _thesis(group, "success_rate"), "o", mfc="none", mec="tab:red", label="thesis SR")
        ax.set_title(axes[name].get("label", name), fontsize=9)
        ax.set_ylim(-0.02, 1.05)
    panels[0][0].set_ylabel("rate")
    panels[0][0].legend(fontsize=7)
    return _save(fig, path)


def warm_up_bars(rows: Sequence[Mapping], path: Path) -> Path:
    """Success and collision before and after fine-tuning, per configuration, with Wilson bars."""
    fig, panels = plt.subplots(1, 2, figsize=(8, 3.4))
    x = np.arange(len(rows))
    for ax, key in zip(panels, ("success", "collision"), strict=True):
        for k, (phase, shift) in enumerate((("before", -0.2), ("after", 0.2))):
            ms = [r[phase] for r in rows]
            ax.bar(x + shift, [m[f"{key}_rate"] for m in ms], width=0.4, yerr=_yerr(ms, key), capsize=3,
                   color=("tab:blue", "tab:purple")[k], alpha=0.8, label="zero-shot" if k == 0 else "after warm-up")
            thesis = [((r.get("thesis") or {}).get(phase) or {}).get(f"{key}_rate", np.nan) for r in rows]
            ax.plot(x + shift, thesis, "o", mfc="none", mec="tab:red", label="thesis" if k == 1 else None)
        ax.set_xticks(x, [r["id"] for r in rows])
        ax.set_ylim(0, 1.05)
        ax.set_title(f"{key} rate")
    panels[0].legend(fontsize=7, loc="lower left")
    return _save(fig, path)


def pick_episodes(episodes: Sequence[Mapping], k: int) -> list[int]:
    """Up to ``k`` episode indices: the first of each failure kind, then the first success, then the rest."""
    firsts: dict[str, int] = {}
    for e in episodes:
        firsts.setdefault(e["failure"] or "success", e["index"])
    chosen = [i for kind, i in firsts.items() if kind != "success"]
    chosen += [firsts["success"]] if "success" in firsts else []
    chosen += [e["index"] for e in episodes if e["index"] not in chosen]
    return chosen[:k]


def draw_arena(ax: plt.Axes, t: Trajectory) -> float:
    """Walls, boxes and the goal radius of an episode's scene; returns the arena size drawn."""
    a = t.arena_size or float(np.max(np.abs(t.positions))) + 1.0
    ax.add_patch(Rectangle((0, 0), a, a, fill=False, lw=1.5))
    for cx, cy, hx, hy in t.boxes:
        ax.add_patch(Rectangle((cx - hx, cy - hy), 2 * hx, 2 * hy, color="0.45"))
    ax.add_patch(Circle(tuple(t.goal), t.success_radius, color="gold", alpha=0.8))
    ax.set_xlim(-0.5, a + 0.5)
    ax.set_ylim(-0.5, a + 0.5)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=7)
    return a


def trajectory_plot(traj_path: Path, episodes: Sequence[Mapping], indices: Sequence[int], path: Path,
                    title: str) -> Path:
    """The chosen episodes over the arena: walls, boxes, cylinder tracks, goal radius, start and robot path."""
    trajs = load_trajectories(traj_path)
    fig, panels = plt.subplots(1, len(indices), figsize=(3.3 * len(indices), 3.5), squeeze=False)
    for ax, i in zip(panels[0], indices, strict=True):
        t, e = trajs[i], episodes[i]
        draw_arena(ax, t)
        for m, radius in enumerate(t.cylinder_radii):
            track = t.cylinders[:, m]
            ax.plot(track[:, 0], track[:, 1], color="tab:cyan", lw=0.6, alpha=0.7)
            ax.add_patch(Circle(tuple(track[-1]), radius, color="tab:cyan", alpha=0.6))
        ax.plot(t.positions[:, 0], t.positions[:, 1], color=OUTCOME_COLOURS.get(e["outcome"], "k"), lw=1.2)
        ax.plot(*t.positions[0], "k^", ms=5)
        ax.plot(*t.positions[-1], "kx", ms=6)
        ax.set_title(f"ep {i}: {e['failure'] or 'success'}\n{e['length']} steps, {e['path_length']:.1f} m", fontsize=8)
    fig.suptitle(title, fontsize=9)
    return _save(fig, path)


def _trajectory_plots(runs: Sequence[tuple[str, Mapping]], out: Path, per_config: int) -> list[Path]:
    paths = []
    for name, m in runs:
        if m.get("trajectories") and m["episodes"]:
            indices = pick_episodes(m["episodes"], per_config)
            paths.append(trajectory_plot(Path(m["trajectories"]), m["episodes"], indices, out / f"traj_{name}.png",
                                         name))
    return paths


def recorded_runs(result: Mapping) -> list[tuple[str, Mapping]]:
    """(name, metrics) of every set of recorded episodes: one per configuration, before/after for warm-up."""
    rows = result["configurations"]
    if result["kind"] == "warm_up":
        return [(f"{r['id']}_{p}", r[p]) for r in rows for p in ("before", "after")]
    return [(r["id"], r) for r in rows]


def suite_plots(result: Mapping, out_dir: Path, per_config: int = 4) -> list[Path]:
    """Every figure of one suite into ``<out_dir>/plots``."""
    out = Path(out_dir) / "plots"
    out.mkdir(parents=True, exist_ok=True)
    rows, name = result["configurations"], result["suite"]
    if result["kind"] == "warm_up":
        paths = [warm_up_bars(rows, out / "warm_up_before_after.png")]
    else:
        paths = [success_bars(rows, out / "success.png", f"{name}: success with 95% Wilson intervals"),
                 axis_heatmap(rows, out / "heatmap.png", f"{name}: success by axis")]
        if "axes" in result["settings"]:
            paths.append(stress_curves(rows, result["settings"]["axes"], out / "stress_axes.png"))
    return paths + _trajectory_plots(recorded_runs(result), out, per_config) if per_config > 0 else paths
