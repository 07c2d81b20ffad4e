"""Which fresh episodes do many runs fail? Failure counts per episode against what independent runs would give.

    python -m nrnh_torchrl.studies.hard_episodes <root> [<root> ...] [--frames final|<frames>] [--scenes]
                                                    [--out DIR]

Every root is a folder of runs re-tested by ``nrnh_torchrl.studies.retest``; their re-tests met the same fresh
episodes (evaluate.py's seeds do not depend on the run). If runs failed independently of the episode, the number
of runs failing one episode would follow the Poisson-binomial law of the runs' own failure rates. Far more
episodes failed by most runs than that law allows means the failures sit in particular scenes (the layout, not
the agent's luck): the case for training more on such scenes. Writes ``hard_episodes.md`` and ``.csv``: the
observed and expected number of episodes per failure count, then the hardest episodes with their failure kinds.
``--scenes`` (SphereNav) adds what the scenes of the hard, the sometimes-failed and the never-failed episodes look
like (``scene_geometry.py``: start clearance, a box across the start-goal line).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from collections import Counter
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from nrnh_torchrl.core.checkpoint import load_checkpoint
from nrnh_torchrl.core.cli import report_or_exit
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.report import fmt, md_table, write_md_csv
from nrnh_torchrl.studies.retest_paired import frames_wanted, retested
from nrnh_torchrl.studies.scene_geometry import scene_rows

SAME_EPISODES = ("trained_env", "seed", "n")


def collect(roots: Sequence[Path], frames: str = "final") -> list[tuple[str, Mapping, Path]]:
    """(run label, re-test configuration, its results file) of every selected checkpoint; all must have met the
    same episodes."""
    if frames != "final" and not frames.isdigit():
        raise ConfigError(f"--frames {frames!r} is invalid; allowed: final or a frame count")
    runs = []
    for root in roots:
        for (seed, at), (path, config) in sorted(retested(Path(root)).items()):
            if frames_wanted(frames, (seed, at), config):
                runs.append((f"{Path(root).name}/s{seed}@{at}", config, path))
    if len(runs) < 2:
        raise ConfigError(f"need at least 2 re-tested checkpoints for --frames {frames}; found {len(runs)} below "
                          f"{[str(r) for r in roots]}")
    _, first, first_path = runs[0]
    for _, config, path in runs[1:]:
        for field in SAME_EPISODES:
            if config[field] != first[field]:
                raise ConfigError(f"{path} and {first_path} did not run the same episodes ({field}: "
                                  f"{config[field]!r} against {first[field]!r}); re-test both alike")
    return runs


def poisson_binomial(p: Sequence[float]) -> np.ndarray:
    """P(k of the independent events happen), k = 0 … len(p), by the exact recursion."""
    dist = np.zeros(len(p) + 1)
    dist[0] = 1.0
    for q in p:
        dist[1:] = dist[1:] * (1.0 - q) + dist[:-1] * q
        dist[0] *= 1.0 - q
    return dist


def analyse(runs: Sequence[tuple[str, Mapping, Path]], top: int = 10) -> dict:
    """Per-episode failure counts, their histogram against independence, and the ``top`` hardest episodes."""
    failed = np.array([[e["outcome"] != "success" for e in c["episodes"]] for _, c, _ in runs], dtype=bool)
    n_runs, n = failed.shape
    counts = failed.sum(axis=0)
    expected = n * poisson_binomial(failed.mean(axis=1).tolist())
    observed = np.bincount(counts, minlength=n_runs + 1)
    half = (n_runs + 1) // 2
    kinds = [Counter(c["episodes"][i].get("failure") or c["episodes"][i]["outcome"] for _, c, _ in runs
                     if c["episodes"][i]["outcome"] != "success") for i in range(n)]
    order = sorted(range(n), key=lambda i: (-counts[i], i))[:top]
    return {
        "runs": [label for label, _, _ in runs], "episodes": n, "failed_by": counts.tolist(),
        "histogram": [{"failed_by": k, "observed": int(observed[k]), "expected": float(expected[k])}
                      for k in range(n_runs + 1)],
        "at_least_half": {"runs": half, "observed": int(observed[half:].sum()),
                          "expected": float(expected[half:].sum())},
        "never_failed": int(observed[0]), "never_solved": int(observed[n_runs]),
        "hardest": [{"index": i, "failed_by": int(counts[i]), "kinds": dict(kinds[i].most_common()),
                     "runs": [label for (label, _, _), f in zip(runs, failed[:, i], strict=True) if f]}
                    for i in order if counts[i] > 0],
    }


def scene_groups(runs: Sequence[tuple[str, Mapping, Path]], failed_by: Sequence[int], half: int) -> list[dict]:
    """Scene measures of the episodes failed by at least ``half`` of the runs, by fewer, and by none."""
    _, config, path = runs[0]
    train_cfg = load_checkpoint(Path(json.loads(path.read_text())["checkpoint"]))["config"]
    scenes = scene_rows(train_cfg["env"], train_cfg.get("reward"), int(config["seed"]), int(config["n"]))
    groups = (("failed by at least half", lambda k: k >= half), ("failed by fewer", lambda k: 0 < k < half),
              ("never failed", lambda k: k == 0))
    out = []
    for name, member in groups:
        rows = [r for r, k in zip(scenes, failed_by, strict=True) if member(k)]
        if rows:
            out.append({"group": name, "episodes": len(rows),
                        "box_across": sum(r["box_across"] for r in rows) / len(rows),
                        "start_clearance_median": statistics.median(r["start_clearance"] for r in rows),
                        "start_goal_distance_median": statistics.median(r["start_goal_distance"] for r in rows)})
    return out


def markdown(result: Mapping) -> str:
    h = result["at_least_half"]
    lines = [f"{len(result['runs'])} re-tested checkpoints on the same {result['episodes']} fresh episodes: "
             + ", ".join(f"`{r}`" for r in result["runs"]), "",
             f"Episodes failed by at least {h['runs']} of them: **{h['observed']}**, against {fmt(h['expected'])} "
             f"if runs failed independently of the episode. Never failed: {result['never_failed']}; failed by "
             f"every run: {result['never_solved']}.", ""]
    lines += md_table(["failed by (runs)", "episodes observed", "expected if independent"],
                      [[r["failed_by"], r["observed"], fmt(r["expected"])] for r in result["histogram"]])
    lines += ["", "Hardest episodes:", ""]
    lines += md_table(["episode", "failed by", "failure kinds", "runs that failed it"],
                      [[r["index"], r["failed_by"], ", ".join(f"{k} {v}" for k, v in r["kinds"].items()),
                        ", ".join(r["runs"])] for r in result["hardest"]])
    if result.get("scenes"):
        lines += ["", "Their scenes (a box across the straight start-goal line; the shortest lidar range at the "
                  "start):", ""]
        lines += md_table(["episodes", "n", "box across the line", "start clearance, median (m)",
                           "start-goal distance, median (m)"],
                          [[g["group"], g["episodes"], fmt(g["box_across"]), fmt(g["start_clearance_median"]),
                            fmt(g["start_goal_distance_median"])] for g in result["scenes"]])
    return "\n".join([*lines, ""])


def hard_episodes_report(roots: Sequence[Path], frames: str = "final", out_dir: Path | None = None,
                         top: int = 10, scenes: bool = False) -> dict[str, Path]:
    runs = collect(roots, str(frames))
    result = analyse(runs, top)
    if scenes:
        result["scenes"] = scene_groups(runs, result["failed_by"], result["at_least_half"]["runs"])
    blank = {"kind": "", "failed_by": "", "observed": "", "expected": "", "episode": "", "kinds": "", "runs": ""}
    rows = [blank | {"kind": "histogram", **r} for r in result["histogram"]] + [
        blank | {"kind": "hardest", "failed_by": r["failed_by"], "episode": r["index"],
                 "kinds": ";".join(f"{k}:{v}" for k, v in r["kinds"].items()), "runs": ";".join(r["runs"])}
        for r in result["hardest"]]
    return write_md_csv(Path(out_dir) if out_dir is not None else Path(roots[0]), "hard_episodes",
                        markdown(result), rows)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("roots", type=Path, nargs="+", help="folders of re-tested runs")
    parser.add_argument("--frames", default="final", help="final (default) or one checkpoint's frames")
    parser.add_argument("--out", type=Path, default=None, help="output folder (default: the first root)")
    parser.add_argument("--top", type=int, default=10, help="hardest episodes listed")
    parser.add_argument("--scenes", action="store_true", help="describe the scenes of each group (SphereNav)")
    args = parser.parse_args(argv)
    return report_or_exit(lambda: hard_episodes_report(args.roots, args.frames, args.out, args.top, args.scenes))


if __name__ == "__main__":
    sys.exit(main())
