"""Two configurations' re-tests compared episode by episode, seed by seed, and pooled over seeds.

    python -m nrnh_torchrl.studies.retest_paired <root A> <root B> [--frames final|all|<frames>] [--out DIR]

Each root is a folder of finished runs that ``nrnh_torchrl.studies.retest`` has re-tested. The re-test's
episodes do not depend on the run (evaluate.py's seeds), so run A and run B of the same training seed met the
same fresh episodes: an episode that one checkpoint solves and the other does not is a discordant pair, and the
exact McNemar test on those is far more sensitive than comparing two independent proportions. The pooled row sums
the discordant pairs over seeds (each seed's episodes paired once). A pair whose episodes are not the same (a
different env, configuration seed or episode count) is refused rather than compared.
Writes ``retest_paired.md`` and ``.csv`` (default: in root A).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

from nrnh_torchrl.core.cli import report_or_exit
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.paired import p_text, paired_counts
from nrnh_torchrl.evaluation.report import fmt, md_table, write_md_csv
from nrnh_torchrl.evaluation.stats import mcnemar_exact
from nrnh_torchrl.spherenav.algo_selection import finished_runs


def retested(root: Path) -> dict[tuple[int, int], tuple[Path, Mapping]]:
    """(run seed, frames) -> (results file, its only configuration) for every re-tested checkpoint below ``root``."""
    found: dict[tuple[int, int], tuple[Path, Mapping]] = {}
    for run_dir, summary in finished_runs(root):
        for path in sorted((run_dir / "eval" / "retest").glob("*/results.json")):
            key = (int(summary["seed"]), int(path.parent.name))
            if key in found:
                raise ConfigError(f"{root} holds two re-tested runs of seed {key[0]} ({found[key][0]} and {path}); "
                                  "pass folders with one run per seed")
            result = json.loads(path.read_text())
            found[key] = (path, {**result["configurations"][0], "trained_env": result["trained_env"],
                                 "final": key[1] == int(summary["frames"])})
    if not found:
        raise ConfigError(f"no re-tested checkpoint below {root}; run "
                          f"`python -m nrnh_torchrl.studies.retest {root}` first")
    return found


def _successes(config: Mapping) -> list[bool]:
    return [e["outcome"] == "success" for e in config["episodes"]]


def compare_pair(path_a: Path, a: Mapping, path_b: Path, b: Mapping) -> dict:
    """Discordant counts and the exact McNemar p of two re-tests of the same episodes."""
    for field in ("trained_env", "seed", "n"):
        if a[field] != b[field]:
            raise ConfigError(f"{path_a} and {path_b} did not run the same episodes ({field}: {a[field]!r} against "
                              f"{b[field]!r}); re-test both with the same --episodes on the same env")
    return paired_counts(_successes(a), _successes(b))


def frames_wanted(frames: str, key: tuple[int, int], config: Mapping) -> bool:
    """Whether ``--frames`` (final, all or a frame count) selects the re-test of (seed, frames) ``key``."""
    if frames == "all":
        return True
    if frames == "final":
        return bool(config["final"])
    return key[1] == int(frames)


def paired_rows(root_a: Path, root_b: Path, frames: str = "final") -> list[dict]:
    """One row per (seed, frames) that both roots re-tested (and ``frames`` selects), then a pooled row."""
    if frames not in ("final", "all") and not frames.isdigit():
        raise ConfigError(f"--frames {frames!r} is invalid; allowed: final, all or a frame count")
    a, b = retested(root_a), retested(root_b)
    keys = [k for k in sorted(a) if k in b and frames_wanted(frames, k, a[k][1]) and frames_wanted(frames, k, b[k][1])]
    if not keys:
        raise ConfigError(f"{root_a} and {root_b} share no re-tested (seed, frames) for --frames {frames} "
                          f"(A: {sorted(a)}; B: {sorted(b)})")
    rows = [{"seed": s, "frames": f, **compare_pair(*a[(s, f)], *b[(s, f)])} for s, f in keys]
    n = sum(r["n"] for r in rows)
    only_a, only_b = sum(r["only_a"] for r in rows), sum(r["only_b"] for r in rows)
    pooled = {"seed": "pooled", "frames": frames, "n": n,
              "success_a": sum(r["success_a"] * r["n"] for r in rows) / n,
              "success_b": sum(r["success_b"] * r["n"] for r in rows) / n,
              "only_a": only_a, "only_b": only_b, "p": mcnemar_exact(only_a, only_b)}
    return [*rows, pooled]


def markdown(root_a: Path, root_b: Path, rows: Sequence[Mapping]) -> str:
    header = ["seed", "frames", "n", "fresh SR A", "fresh SR B", "solved only by A", "solved only by B",
              "exact McNemar p"]
    body = [[r["seed"], r["frames"], r["n"], fmt(r["success_a"]), fmt(r["success_b"]), r["only_a"], r["only_b"],
             p_text(r["p"])] for r in rows]
    return "\n".join([f"A: `{root_a}`", "", f"B: `{root_b}`", "", *md_table(header, body), ""])


def paired_report(root_a: Path, root_b: Path, frames: str = "final", out_dir: Path | None = None) -> dict[str, Path]:
    rows = paired_rows(Path(root_a), Path(root_b), str(frames))
    return write_md_csv(Path(out_dir) if out_dir is not None else Path(root_a), "retest_paired",
                        markdown(root_a, root_b, rows), rows)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a", type=Path, help="re-tested runs of configuration A")
    parser.add_argument("b", type=Path, help="re-tested runs of configuration B")
    parser.add_argument("--frames", default="final", help="final (default), all, or one checkpoint's frames")
    parser.add_argument("--out", type=Path, default=None, help="output folder (default: A)")
    args = parser.parse_args(argv)
    return report_or_exit(lambda: paired_report(args.a, args.b, args.frames, args.out))


if __name__ == "__main__":
    sys.exit(main())
