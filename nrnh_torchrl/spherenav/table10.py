"""Thesis §4.2, Table 10: the refined safety-aware DDPG against the final TD3 and SAC, over seeds.

    python train.py -m env=spherenav_refined algo=ddpg train.total_frames=50000 seed=1,2,3 \\
        hydra.sweep.dir=<root>/refined
    python train.py -m env=spherenav_final algo=td3,sac seed=1,2,3 hydra.sweep.dir=<root>/final
    python -m nrnh_torchrl.spherenav.table10 <root> [--episodes N] [--workers W]

Each env brings its own reward (``reward=for_env/<env>``: §3.2.2's refined reward, §3.2.3's final one). Every
finished run below ``<root>`` is evaluated with deterministic actions on its own training env
(``suite=trained_env``, the same episodes for every run of an env, seeds disjoint from training); the table goes to
``table10.md`` / ``table10.csv`` in ``<root>``. The thesis gives no n and no training budget for Table 10; its
DDPG row counts a collision and a success in the same episode (CR 100 % beside SR 50.5 %), where an episode here
has one outcome.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

from nrnh_torchrl.core.cli import add_suite_tool_arguments, report_or_exit
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.metrics import pooled_successes
from nrnh_torchrl.evaluation.report import fmt, md_table, write_md_csv
from nrnh_torchrl.spherenav.algo_selection import Run, evaluate_runs, find_runs, seeds_cell
from nrnh_torchrl.spherenav.generalisation import verdict

SUITE = "trained_env"
# Table 10 (thesis §4.2): version, SR, CR, average reward, path length (the DDPG row in steps, the others in m)
THESIS = {
    ("spherenav_refined", "ddpg"): {"version": "Refined safety-aware baseline", "success_rate": 0.505,
                                    "collision_rate": 1.00, "mean_return": -6262.0, "mean_length": 861.0},
    ("spherenav_final", "td3"): {"version": "Final safety-aware framework", "success_rate": 1.00,
                                 "collision_rate": 0.00, "mean_return": 135.99, "mean_path_length": 3.79},
    ("spherenav_final", "sac"): {"version": "Final safety-aware framework", "success_rate": 1.00,
                                 "collision_rate": 0.00, "mean_return": 136.15, "mean_path_length": 3.79},
}
ROW_ORDER = list(THESIS)


def _rows(runs: Sequence[Run], results: Mapping) -> list[Mapping]:
    return [results[(r.path, SUITE)]["configurations"][0] for r in runs]


def table_rows(runs: Sequence[Run], results: Mapping) -> list[dict]:
    """One row per (env, algo) in Table 10's order: our seed means and pooled success beside the thesis's."""
    groups: dict[tuple[str, str], list[Run]] = {}
    for run in runs:
        groups.setdefault((run.env, run.algo), []).append(run)
    unknown = sorted(set(groups) - set(THESIS))
    if unknown:
        raise ConfigError(f"runs of env={unknown[0][0]} algo={unknown[0][1]} below the root are not a Table 10 row; "
                          "Table 10 has: " + ", ".join(f"env={e} algo={a}" for e, a in ROW_ORDER))
    out = []
    for key in [k for k in ROW_ORDER if k in groups]:
        group = sorted(groups[key], key=lambda r: r.seed)
        metrics = _rows(group, results)
        k, n, lo, hi = pooled_successes(metrics)
        thesis = THESIS[key]
        out.append({
            "env": key[0], "algo": key[1], "version": thesis["version"], "seeds": [r.seed for r in group],
            "per_seed": metrics, "successes": k, "n": n, "success_pooled": k / n, "success_ci": (lo, hi),
            "thesis": thesis,
            "verdict": verdict((lo, hi), thesis["success_rate"], None, (thesis["success_rate"],) * 2),
        })
    return out


def markdown(root: Path, rows: Sequence[Mapping], frames: Sequence[int]) -> str:
    header = ["Version", "Algorithm", "SR (ours)", "SR pooled [95 % Wilson]", "SR (thesis)", "verdict",
              "CR (ours)", "CR (thesis)", "Avg. reward (ours)", "Avg. reward (thesis)", "Path length (ours)",
              "Path length (thesis)"]
    body = []
    for row in rows:
        m, t = row["per_seed"], row["thesis"]
        in_steps = "mean_length" in t  # the thesis gives the DDPG row's path length in steps
        path_key = "mean_length" if in_steps else "mean_path_length"
        unit = " steps" if in_steps else " m"
        body.append([
            row["version"], row["algo"].upper(), seeds_cell([x["success_rate"] for x in m], 3),
            f"{row['successes']}/{row['n']} [{row['success_ci'][0]:.3f}, {row['success_ci'][1]:.3f}]",
            fmt(t["success_rate"], 3), row["verdict"], seeds_cell([x["collision_rate"] for x in m], 3),
            fmt(t["collision_rate"], 3), seeds_cell([x["mean_return"] for x in m], 2), fmt(t["mean_return"], 2),
            seeds_cell([x[path_key] for x in m], 1 if in_steps else 2) + unit,
            fmt(t[path_key], 1 if in_steps else 2) + unit,
        ])
    seeds = sorted({s for row in rows for s in row["seeds"]})
    return "\n".join([
        f"# Table 10 (thesis §4.2) of `{root.name}`", "",
        "Deterministic actions on each run's own training env, the same episodes for every run of an env (random "
        "starts, seeds disjoint from training). A cell is the mean over seeds, then each seed's value (seeds "
        + ", ".join(str(s) for s in seeds) + "); the verdict compares the pooled success interval with the "
        "thesis's rate (it gives no n). Checkpoint frames: " + ", ".join(str(f) for f in frames) + ".", "",
        *md_table(header, body), "",
    ])


def csv_rows(rows: Sequence[Mapping], runs: Sequence[Run]) -> list[dict]:
    paths = {(r.env, r.algo, r.seed): r.path for r in runs}
    out = []
    for row in rows:
        for seed, m in zip(row["seeds"], row["per_seed"], strict=True):
            out.append({"env": row["env"], "algo": row["algo"], "seed": seed, "n": m["n"],
                        "success_rate": m["success_rate"], "success_lo": m["success_ci"][0],
                        "success_hi": m["success_ci"][1], "collision_rate": m["collision_rate"],
                        "timeout_rate": m["timeout_rate"], "mean_return": m["mean_return"],
                        "mean_length": m["mean_length"], "mean_path_length": m["mean_path_length"],
                        "thesis_success_rate": row["thesis"]["success_rate"], "verdict": row["verdict"],
                        "run_dir": paths[(row["env"], row["algo"], seed)].name})
    return out


def table10_report(root: Path, episodes: int | None = None, workers: str | int = "auto", force: bool = False,
                   out_dir: Path | None = None, extra: Sequence[str] = ()) -> dict[str, Path]:
    """Evaluate the runs below ``root`` where needed and write ``table10.md`` / ``.csv``."""
    root = Path(root)
    if not root.is_dir():
        raise ConfigError(f"Table 10 runs dir {root} does not exist")
    runs = find_runs(root)
    results = evaluate_runs(runs, episodes, workers, force, extra, suites=(SUITE,))
    rows = table_rows(runs, results)
    frames = sorted({results[(r.path, SUITE)]["checkpoint_frames"] for r in runs})
    out = Path(out_dir) if out_dir is not None else root
    return write_md_csv(out, "table10", markdown(root, rows, frames), csv_rows(rows, runs))


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs_dir", type=Path)
    parser.add_argument("--episodes", type=int, default=None, help="episodes per run (suite default: 100)")
    add_suite_tool_arguments(parser, "the runs dir")
    args = parser.parse_args(argv)
    return report_or_exit(lambda: table10_report(args.runs_dir, args.episodes, args.workers, args.force, args.out,
                                                 args.overrides))


if __name__ == "__main__":
    sys.exit(main())
