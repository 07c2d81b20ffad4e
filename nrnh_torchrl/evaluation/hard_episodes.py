"""Which fresh episodes do many runs fail? Failure counts per episode against what independent runs would give.

    python -m nrnh_torchrl.evaluation.hard_episodes <root> [<root> ...] [--frames final|<frames>] [--out DIR]

Every root is a folder of runs re-tested by ``nrnh_torchrl.evaluation.retest``; their re-tests met the same fresh
episodes (evaluate.py's seeds do not depend on the run). If runs failed independently of the episode, the number
of runs failing one episode would follow the Poisson-binomial law of the runs' own failure rates. Far more
episodes failed by most runs than that law allows means the failures sit in particular scenes (the layout, not
the agent's luck): the case for training more on such scenes. Writes ``hard_episodes.md`` and ``.csv``: the
observed and expected number of episodes per failure count, then the hardest episodes with their failure kinds.
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from nrnh_torchrl.cli import report_or_exit
from nrnh_torchrl.errors import ConfigError
from nrnh_torchrl.evaluation.report import fmt, md_table, write_md_csv
from nrnh_torchrl.evaluation.retest_paired import frames_wanted, retested

SAME_EPISODES = ("trained_env", "seed", "n")


def collect(roots: Sequence[Path], frames: str = "final") -> list[tuple[str, Mapping]]:
    """(run label, re-test configuration) of every selected checkpoint; all must have met the same episodes."""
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
    first_label, first, first_path = runs[0]
    for _, config, path in runs[1:]:
        for field in SAME_EPISODES:
            if config[field] != first[field]:
                raise ConfigError(f"{path} and {first_path} did not run the same episodes ({field}: "
                                  f"{config[field]!r} against {first[field]!r}); re-test both alike")
    return [(label, config) for label, config, _ in runs]


def poisson_binomial(p: Sequence[float]) -> np.ndarray:
    """P(k of the independent events happen), k = 0 … len(p), by the exact recursion."""
    dist = np.zeros(len(p) + 1)
    dist[0] = 1.0
    for q in p:
        dist[1:] = dist[1:] * (1.0 - q) + dist[:-1] * q
        dist[0] *= 1.0 - q
    return dist


def analyse(runs: Sequence[tuple[str, Mapping]], top: int = 10) -> dict:
    """Per-episode failure counts, their histogram against independence, and the ``top`` hardest episodes."""
    failed = np.array([[e["outcome"] != "success" for e in c["episodes"]] for _, c in runs], dtype=bool)
    n_runs, n = failed.shape
    counts = failed.sum(axis=0)
    expected = n * poisson_binomial(failed.mean(axis=1).tolist())
    observed = np.bincount(counts, minlength=n_runs + 1)
    half = (n_runs + 1) // 2
    kinds = [Counter(c["episodes"][i].get("failure") or c["episodes"][i]["outcome"] for _, c in runs
                     if c["episodes"][i]["outcome"] != "success") for i in range(n)]
    order = sorted(range(n), key=lambda i: (-counts[i], i))[:top]
    return {
        "runs": [label for label, _ in runs], "episodes": n,
        "histogram": [{"failed_by": k, "observed": int(observed[k]), "expected": float(expected[k])}
                      for k in range(n_runs + 1)],
        "at_least_half": {"runs": half, "observed": int(observed[half:].sum()),
                          "expected": float(expected[half:].sum())},
        "never_failed": int(observed[0]), "never_solved": int(observed[n_runs]),
        "hardest": [{"index": i, "failed_by": int(counts[i]), "kinds": dict(kinds[i].most_common())} for i in order
                    if counts[i] > 0],
    }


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
    lines += md_table(["episode", "failed by", "failure kinds"],
                      [[r["index"], r["failed_by"], ", ".join(f"{k} {v}" for k, v in r["kinds"].items())]
                       for r in result["hardest"]])
    return "\n".join([*lines, ""])


def hard_episodes_report(roots: Sequence[Path], frames: str = "final", out_dir: Path | None = None,
                         top: int = 10) -> dict[str, Path]:
    result = analyse(collect(roots, str(frames)), top)
    blank = {"kind": "", "failed_by": "", "observed": "", "expected": "", "episode": "", "kinds": ""}
    rows = [blank | {"kind": "histogram", **r} for r in result["histogram"]] + [
        blank | {"kind": "hardest", "failed_by": r["failed_by"], "episode": r["index"],
                 "kinds": ";".join(f"{k}:{v}" for k, v in r["kinds"].items())} for r in result["hardest"]]
    return write_md_csv(Path(out_dir) if out_dir is not None else Path(roots[0]), "hard_episodes",
                        markdown(result), rows)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("roots", type=Path, nargs="+", help="folders of re-tested runs")
    parser.add_argument("--frames", default="final", help="final (default) or one checkpoint's frames")
    parser.add_argument("--out", type=Path, default=None, help="output folder (default: the first root)")
    parser.add_argument("--top", type=int, default=10, help="hardest episodes listed")
    args = parser.parse_args(argv)
    return report_or_exit(lambda: hard_episodes_report(args.roots, args.frames, args.out, args.top))


if __name__ == "__main__":
    sys.exit(main())
