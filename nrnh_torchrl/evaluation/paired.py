"""Two agents on the same suite, compared episode by episode: ``python -m nrnh_torchrl.evaluation.paired A B``.

A suite fixes its evaluation seeds, so two checkpoints evaluated on it (``evaluate.py suite=... checkpoint=...``)
meet the same episodes. Per configuration this reads both runs' ``trajectories/<config>.npz``, checks that the
episodes are the same (start, goal and obstacles), and reports each agent's success rate, the episodes only one
of them solved, and the exact McNemar p on those. Writes ``paired.md`` (default: beside A's results).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from nrnh_torchrl.core.cli import report_or_exit
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.config_eval import TRAJECTORY_DIR
from nrnh_torchrl.evaluation.report import fmt, md_table
from nrnh_torchrl.evaluation.stats import mcnemar_exact
from nrnh_torchrl.evaluation.trajectories import Trajectory, load_trajectories


def same_episode(a: Trajectory, b: Trajectory) -> bool:
    return (np.array_equal(a.positions[0], b.positions[0]) and np.array_equal(a.goal, b.goal)
            and np.array_equal(a.boxes, b.boxes) and np.array_equal(a.cylinders[0], b.cylinders[0]))


def compare_configuration(name: str, a: Sequence[Trajectory], b: Sequence[Trajectory]) -> dict:
    if len(a) != len(b):
        raise ConfigError(f"configuration {name}: {len(a)} episodes in A, {len(b)} in B; evaluate both with the "
                          "same episodes=")
    for i, (ta, tb) in enumerate(zip(a, b, strict=True)):
        if not same_episode(ta, tb):
            raise ConfigError(f"configuration {name}, episode {i}: A and B did not run the same episode (start, "
                              "goal or obstacles differ); evaluate both with the same suite, seed and env_params")
    return {"configuration": name, **paired_counts([t.succeeded for t in a], [t.succeeded for t in b])}


def paired_counts(success_a: Sequence[bool], success_b: Sequence[bool]) -> dict:
    """n, both success rates, the episodes only A / only B solved, and the exact McNemar p on those."""
    sa, sb = np.asarray(success_a, dtype=bool), np.asarray(success_b, dtype=bool)
    only_a, only_b = int(np.sum(sa & ~sb)), int(np.sum(sb & ~sa))
    return {"n": len(sa), "success_a": float(sa.mean()), "success_b": float(sb.mean()),
            "only_a": only_a, "only_b": only_b, "p": mcnemar_exact(only_a, only_b)}


def p_text(p: float) -> str:
    return "< 0.001" if p < 0.001 else fmt(p, 3)


def compare(dir_a: Path, dir_b: Path, out: Path | None = None) -> dict[str, Path]:
    """Compare every configuration both evaluation folders hold; returns the markdown's path."""
    for d in (dir_a, dir_b):
        if not (Path(d) / TRAJECTORY_DIR).is_dir():
            raise ConfigError(f"{d} has no {TRAJECTORY_DIR}/ folder; run evaluate.py there with trajectories=true")
    files_a = {p.stem: p for p in sorted((Path(dir_a) / TRAJECTORY_DIR).glob("*.npz"))}
    files_b = {p.stem: p for p in sorted((Path(dir_b) / TRAJECTORY_DIR).glob("*.npz"))}
    names = [n for n in files_a if n in files_b]
    if not names:
        raise ConfigError(f"{dir_a} and {dir_b} share no configuration (A: {', '.join(files_a) or 'none'}; "
                          f"B: {', '.join(files_b) or 'none'})")
    rows = [compare_configuration(n, load_trajectories(files_a[n]), load_trajectories(files_b[n])) for n in names]
    header = ["configuration", "n", "SR A", "SR B", "solved only by A", "solved only by B", "exact McNemar p"]
    table = [[r["configuration"], r["n"], fmt(r["success_a"], 2), fmt(r["success_b"], 2), r["only_a"], r["only_b"],
              p_text(r["p"])] for r in rows]
    text = "\n".join([f"A: `{dir_a}`", "", f"B: `{dir_b}`", "", *md_table(header, table)]) + "\n"
    path = Path(out) if out is not None else Path(dir_a) / "paired.md"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return {"markdown": path}


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a", type=Path, help="evaluate.py output folder of agent A")
    parser.add_argument("b", type=Path, help="evaluate.py output folder of agent B (same suite)")
    parser.add_argument("--out", type=Path, default=None, help="markdown file (default: <a>/paired.md)")
    args = parser.parse_args(argv)
    return report_or_exit(lambda: compare(args.a, args.b, args.out))


if __name__ == "__main__":
    sys.exit(main())
