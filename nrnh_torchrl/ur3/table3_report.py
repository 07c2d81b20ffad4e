"""Table 3 of the UR3 paper from per-seed results: markdown and JSON beside the paper's rows, and a 3-D path plot."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from scipy import stats

LABELS = {"q_learning": "Q-Learning", "sarsa": "SARSA", "dqn": "Deep Q-Network", "deep_sarsa": "Deep SARSA"}
# Paper Table 3 (Gazebo + ROS, wall times in hours).
PAPER = {
    "q_learning": {"episodes": 500, "best_episode": 279, "best_time": "04:55 h", "points": 63, "delta_pct": 2.98,
                   "time_default_s": 5.25, "time_bspline_s": 2.27},
    "sarsa": {"episodes": 800, "best_episode": 772, "best_time": "18:29 h", "points": 92, "delta_pct": 8.48,
              "time_default_s": 7.83, "time_bspline_s": 4.33},
    "dqn": {"episodes": 500, "best_episode": 440, "best_time": "15:48 h", "points": 83, "delta_pct": 4.16,
            "time_default_s": 6.57, "time_bspline_s": 2.89},
    "deep_sarsa": {"episodes": 500, "best_episode": 371, "best_time": "13:25 h", "points": 78, "delta_pct": 2.90,
                   "time_default_s": 6.79, "time_bspline_s": 2.44},
}
NUMERIC = ("episodes", "best_episode", "best_wall_s", "points", "delta_pct", "time_default_s", "time_bspline_s")


def spread(values: Sequence[float]) -> dict:
    """Mean, sample standard deviation (0 for one value), min, max, n and the mean's 95 % t-interval."""
    vals = [float(v) for v in values if v is not None and math.isfinite(float(v))]
    if not vals:
        return {"mean": None, "std": None, "min": None, "max": None, "n": 0}
    std = float(np.std(vals, ddof=1)) if len(vals) > 1 else 0.0
    mean = float(np.mean(vals))
    # 95 % t-interval of the mean over the runs (None for one run)
    half = float(stats.t.ppf(0.975, len(vals) - 1) * std / math.sqrt(len(vals))) if len(vals) > 1 else None
    ci = None if half is None else [mean - half, mean + half]
    return {"mean": mean, "std": std, "min": min(vals), "max": max(vals), "n": len(vals), "ci95": ci}


def aggregate(rows: Sequence[Mapping]) -> dict[str, dict]:
    """Per method: the spread over seeds of each Table 3 column, plus how many seeds reached δ ≤ 5 % and 3 %."""
    out: dict[str, dict] = {}
    for method in dict.fromkeys(r["method"] for r in rows):
        mine = [r for r in rows if r["method"] == method]
        deltas = [r["delta_pct"] for r in mine if r.get("delta_pct") is not None]
        out[method] = {key: spread([r.get(key) for r in mine]) for key in NUMERIC}
        out[method]["seeds"] = len(mine)  # runs: seeds × targets
        out[method]["targets"] = len({r.get("target_seed", 0) for r in mine})
        out[method]["seeds_delta_le_5"] = sum(d <= 5.0 for d in deltas)
        out[method]["seeds_delta_le_3"] = sum(d <= 3.0 for d in deltas)
    return out


def _pm(s: Mapping, fmt: str, unit: str = "") -> str:
    if s["mean"] is None:
        return "—"
    return f"{s['mean']:{fmt}} ± {s['std']:{fmt}}{unit}"


def markdown(agg: Mapping[str, Mapping], rows: Sequence[Mapping], notes: Sequence[str]) -> str:
    head = ("| Learning technique | Number of episodes | Best solution (episode; time) | Points P_i → P_t "
            "| Accuracy error δ_d | Time default | Time B-spline |")
    lines = ["# UR3 goal reaching — paper Table 3 reproduced", "", head, "|" + "---|" * 7]
    for method, a in agg.items():
        label = LABELS.get(method, method)
        best = f"{_pm(a['best_episode'], '.0f')}; {_pm(a['best_wall_s'], '.0f', ' s')}"
        lines.append(f"| {label} (ours, n={a['seeds']}) | {_pm(a['episodes'], '.0f')} | {best} "
                     f"| {_pm(a['points'], '.1f')} | {_pm(a['delta_pct'], '.2f', ' %')} "
                     f"| {_pm(a['time_default_s'], '.2f', ' s')} | {_pm(a['time_bspline_s'], '.2f', ' s')} |")
        p = PAPER.get(method)
        if p:
            lines.append(f"| {label} (paper) | {p['episodes']} | ({p['best_episode']}; {p['best_time']}) "
                         f"| {p['points']} | {p['delta_pct']:.2f} % | {p['time_default_s']:.2f} s "
                         f"| {p['time_bspline_s']:.2f} s |")
    lines += ["", "Mean ± sample standard deviation over runs (n = seeds × targets). Runs reaching δ ≤ 5 % / ≤ 3 %: "
              + ", ".join(f"{LABELS.get(m, m)} {a['seeds_delta_le_5']}/{a['seeds']} / {a['seeds_delta_le_3']}/"
                          f"{a['seeds']}" for m, a in agg.items()) + ".", ""]
    cis = [f"{LABELS.get(m, m)} [{a['delta_pct']['ci95'][0]:.2f}, {a['delta_pct']['ci95'][1]:.2f}] % over "
           f"{a['delta_pct']['n']} runs ({a['targets']} targets)" for m, a in agg.items()
           if a["delta_pct"].get("ci95") is not None]
    if cis:
        lines += ["95 % t-interval of the mean accuracy error δ_d: " + "; ".join(cis) + ".", ""]
    lines += ["## Per run", "", "| method | seed | target seed | episodes | best episode | time (s) | points | δ (%) "
              "| default (s) | B-spline (s) | greedy eval success |", "|" + "---|" * 11]
    for r in rows:
        def f(key: str, fmt: str, row: Mapping = r) -> str:
            return "—" if row.get(key) is None else f"{row[key]:{fmt}}"

        lines.append(f"| {r['method']} | {r['seed']} | {r.get('target_seed', 0)} | {f('episodes', 'd')} "
                     f"| {f('best_episode', 'd')} "
                     f"| {f('best_wall_s', '.1f')} | {f('points', 'd')} | {f('delta_pct', '.2f')} "
                     f"| {f('time_default_s', '.2f')} | {f('time_bspline_s', '.2f')} "
                     f"| {f('eval_success_rate', '.2f')} |")
    lines += ["", "## Notes", ""] + [f"- {n}" for n in notes]
    return "\n".join(lines) + "\n"


def write_tables(out_dir: Path, rows: Sequence[Mapping], notes: Sequence[str], extra: Mapping) -> tuple[Path, Path]:
    """``table3.md`` and ``table3.json`` (rows per seed, aggregates, the paper's rows, settings)."""
    agg = aggregate(rows)
    md = Path(out_dir) / "table3.md"
    md.write_text(markdown(agg, rows, notes))
    js = Path(out_dir) / "table3.json"
    js.write_text(json.dumps({"rows": list(rows), "aggregate": agg, "paper": PAPER, "notes": list(notes), **extra},
                             indent=2) + "\n")
    return md, js


def plot_paths(path: Path, paths: Mapping[str, Mapping[str, np.ndarray]]) -> Path:
    """One 3-D panel per method: raw TCP path, B-spline path, start and target (PNG, Agg backend)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = max(1, len(paths))
    cols = min(2, n)
    rows = math.ceil(n / cols)
    fig = plt.figure(figsize=(6 * cols, 5 * rows))
    for i, (method, p) in enumerate(paths.items(), start=1):
        ax = fig.add_subplot(rows, cols, i, projection="3d")
        raw, smooth, target = p["raw"], p["smooth"], p["target"]
        ax.plot(*raw.T, "-o", ms=2, lw=1, color="tab:blue", label="raw path")
        ax.plot(*smooth.T, "-", lw=2, color="tab:orange", label="B-spline")
        ax.scatter(*raw[0], s=60, color="blue", label="start P_i")
        ax.scatter(*target, s=60, color="red", label="target")
        ax.set_title(f"{LABELS.get(method, method)} ({p.get('caption', '')})")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
        if i == 1:
            ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)
