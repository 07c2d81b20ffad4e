"""Re-test the kept checkpoints of finished runs on fresh episodes: an unbiased number for a selected checkpoint.

    python -m nrnh_torchrl.studies.retest <run dir or a folder of runs> [--episodes 200] [--workers W]

Every in-training evaluation replays the same episodes (``seed + eval.seed_offset``), so quoting the best of a
run's evaluations over-reports the policy it picks, and even the last one carries that one set's luck. This
evaluates every kept checkpoint that has an in-training evaluation on its own training env
(``suite=trained_env``: evaluate.py's seeds, disjoint from training and from the in-training set), marks the
checkpoint the in-training evaluations select (highest SR, the later one on a tie), and pools the fresh
successes of the selected and of the final checkpoints over runs, with Wilson intervals. Writes ``retest.md``
and ``retest.csv``; each checkpoint's suite result goes to ``<run>/eval/retest/<frames>/`` and is reused, or
evaluated again (with a warning naming what differs) when the overrides change the evaluation, e.g.
``action_selection.kind=critic``. To keep both, re-test the variant in another folder holding, per run, real
``<run>/`` and ``<run>/checkpoints/`` folders with symlinks to its ``summary.json``, ``.hydra`` and checkpoint
files (a symlink to a whole run folder is not followed).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

from nrnh_torchrl.core.checkpoint import CheckpointManager
from nrnh_torchrl.core.cli import add_suite_tool_arguments, report_or_exit
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.metrics import pooled_successes
from nrnh_torchrl.evaluation.report import actions_line, fmt, md_table, write_md_csv
from nrnh_torchrl.spherenav.algo_selection import finished_runs, stale_results

DEFAULT_EPISODES = 200


def checkpoints_with_history(run_dir: Path, summary: Mapping) -> list[tuple[int, Path, Mapping]]:
    """(frames, checkpoint file, in-training evaluation) for each kept checkpoint that was evaluated in training."""
    history = {int(e["frames"]): e for e in summary.get("eval_history", [])}
    kept = {int(path.stem.split("_")[1]): path for path in CheckpointManager(run_dir).list()}
    return [(frames, kept[frames], history[frames]) for frames in sorted(kept) if frames in history]


def select(rows: Sequence[Mapping]) -> Mapping:
    """The row the in-training evaluations pick: highest in-training SR, the later checkpoint on a tie."""
    return max(rows, key=lambda r: (r["train_success_rate"], r["frames"]))


def retest_rows(root: Path, episodes: int, workers: str | int, force: bool = False,
                extra: Sequence[str] = ()) -> list[dict]:
    """One row per (run, evaluated checkpoint): in-training SR beside the fresh re-test's rates."""
    from nrnh_torchrl.evaluation.compose import evaluate_config
    from nrnh_torchrl.evaluation.suite_run import run_suites

    plan, jobs = [], []
    for run_dir, summary in finished_runs(root):
        for frames, path, history in checkpoints_with_history(run_dir, summary):
            out = run_dir / "eval" / "retest" / str(frames)
            cfg = evaluate_config("trained_env", [f"checkpoint={path.resolve()}", f"episodes={episodes}",
                                                  f"workers={workers}", "plots=false", "trajectories=false", *extra])
            if force or stale_results(out / "results.json", cfg):
                jobs.append((cfg, out))
            plan.append((run_dir, summary, frames, history, out))
    if not plan:
        raise ConfigError(f"no finished run with kept, evaluated checkpoints at or below {root}; expected "
                          "<run>/summary.json and <run>/checkpoints/ckpt_<frames>.pt at evaluated frames")
    if jobs:
        run_suites(jobs)
    rows = []
    for run_dir, summary, frames, history, out in plan:
        result = json.loads((out / "results.json").read_text())
        fresh = result["configurations"][0]
        rows.append({"run": str(run_dir), "env": summary["env"], "algo": summary["algo"], "seed": summary["seed"],
                     "frames": frames, "train_n": history["n"], "train_success_rate": history["success_rate"],
                     "n": fresh["n"], "success_rate": fresh["success_rate"], "success_lo": fresh["success_ci"][0],
                     "success_hi": fresh["success_ci"][1], "collision_rate": fresh["collision_rate"],
                     "timeout_rate": fresh["timeout_rate"], "final": frames == int(summary["frames"]),
                     "actions": actions_line(result)})
    by_run: dict[str, list[dict]] = {}
    for r in rows:
        by_run.setdefault(r["run"], []).append(r)
    for run_rows in by_run.values():
        chosen = select(run_rows)
        for r in run_rows:
            r["selected"] = r is chosen
    return rows


def markdown(root: Path, rows: Sequence[Mapping]) -> str:
    header = ["run", "seed", "frames", "in-training SR (n)", "fresh SR [95 % Wilson]", "fresh CR", "fresh TO", ""]
    body = [[Path(r["run"]).name, r["seed"], r["frames"], f"{fmt(r['train_success_rate'], 2)} ({r['train_n']})",
             f"{fmt(r['success_rate'])} [{fmt(r['success_lo'])}, {fmt(r['success_hi'])}] (n = {r['n']})",
             fmt(r["collision_rate"]), fmt(r["timeout_rate"]),
             " ".join(w for w, on in (("selected", r["selected"]), ("final", r["final"])) if on)] for r in rows]
    summary = []
    for label, key in (("selected by the in-training evaluations", "selected"), ("final checkpoints", "final")):
        chosen = [r for r in rows if r[key]]
        if chosen:
            k, n, lo, hi = pooled_successes(chosen)
            quoted = sum(r["train_success_rate"] for r in chosen) / len(chosen)
            summary.append(f"- {label} ({len(chosen)} runs): fresh {k}/{n} = {k / n:.3f} [{lo:.3f}, {hi:.3f}]; "
                           f"their in-training SR, mean {quoted:.3f}")
    actions = "; ".join(sorted({r["actions"] for r in rows}))
    return "\n".join([f"# Fresh re-test of `{root}`", "",
                      f"Each checkpoint on new episodes of its own training env ({actions}, "
                      "evaluate.py seeds, disjoint from training and from the in-training evaluation set).", "",
                      *md_table(header, body), "", *summary, ""])


def retest_report(root: Path, episodes: int = DEFAULT_EPISODES, workers: str | int = "auto", force: bool = False,
                  out_dir: Path | None = None, extra: Sequence[str] = ()) -> dict[str, Path]:
    """Re-test what needs it and write ``retest.md`` / ``retest.csv`` (in ``root`` unless ``out_dir``)."""
    root = Path(root)
    if not root.is_dir():
        raise ConfigError(f"run dir {root} does not exist")
    if isinstance(episodes, bool) or not isinstance(episodes, int) or episodes < 1:
        raise ConfigError(f"episodes={episodes!r} is invalid; allowed: an integer >= 1")
    rows = sorted(retest_rows(root, episodes, workers, force, extra), key=lambda r: (r["run"], r["frames"]))
    return write_md_csv(Path(out_dir) if out_dir is not None else root, "retest", markdown(root, rows), rows)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("root", type=Path, help="a run folder, or a folder with runs below it")
    parser.add_argument("--episodes", type=int, default=DEFAULT_EPISODES, help="fresh episodes per checkpoint")
    add_suite_tool_arguments(parser, "root")
    args = parser.parse_args(argv)
    return report_or_exit(lambda: retest_report(args.root, args.episodes, args.workers, args.force, args.out,
                                                args.overrides))


if __name__ == "__main__":
    sys.exit(main())
