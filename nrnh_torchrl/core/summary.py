"""``summary.json`` and the short results table printed at the end of a run."""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from pathlib import Path


def write_summary(run_dir: Path, summary: Mapping) -> Path:
    """Write ``summary.json`` atomically (tmp + rename)."""
    path = Path(run_dir) / "summary.json"
    tmp = path.with_name("summary.json.tmp")
    tmp.write_text(json.dumps(summary, indent=2, sort_keys=False) + "\n")
    os.replace(tmp, path)
    return path


def results_table(summary: Mapping) -> str:
    """A few lines a human reads at the end of a run."""
    ev = summary["eval"]
    lo, hi = ev["success_ci"]
    rows = [
        ("env", summary["env"]),
        ("algo", summary["algo"]),
        ("seed", summary["seed"]),
        ("frames", summary["frames"]),
        ("train episodes", summary["episodes"]),
        ("eval episodes (n)", ev["n"]),
        ("success rate", f"{ev['success_rate']:.3f}  [95% Wilson {lo:.3f}, {hi:.3f}]"),
        ("collision rate", f"{ev['collision_rate']:.3f}"),
        ("timeout rate", f"{ev['timeout_rate']:.3f}"),
        ("mean return", f"{ev['mean_return']:.2f} ± {ev['std_return']:.2f}"),
        ("mean length", f"{ev['mean_length']:.1f}"),
        ("wall time", f"{summary['wall_time_s']:.0f} s"),
    ]
    width = max(len(k) for k, _ in rows)
    lines = ["", "Results", "-" * (width + 40)]
    lines += [f"{k:<{width}}  {v}" for k, v in rows]
    lines.append("-" * (width + 40))
    lines.append(f"run folder: {summary['run_dir']}")
    return "\n".join(lines)
