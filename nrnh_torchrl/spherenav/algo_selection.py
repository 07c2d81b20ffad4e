"""Thesis §4.3 algorithm selection: Tables 11–13 from a multirun of ``algo × controlled env × seed``.

    python train.py -m +experiment=algo_selection algo=sac,td3 \\
        env=spherenav_controlled_static,spherenav_controlled_dynamic seed=1,2,3
    python -m nrnh_torchrl.spherenav.algo_selection <multirun dir> [--episodes N] [--workers W]
    python -m nrnh_torchrl.spherenav.algo_selection <out dir> --agents zoo:<name>,zoo:<name>,...

Every finished run below the folder is evaluated with deterministic actions on its own training env
(``suite=trained_env``: Tables 11–12) and on the four unseen scenes (``suite=unseen``: Table 13), all runs on the
same evaluation episodes (seeds disjoint from training, random starts), through one pool of worker processes.
Suite results go to ``<run>/eval/<suite>/`` and are reused by a later call; the tables go to
``algo_selection.md`` and ``algo_selection.csv`` in the multirun folder. With ``--agents`` the report is on shipped
agents instead: each ``zoo:<name>`` stands for one run, its suite results kept in ``<out dir>/<name>/eval/<suite>/``.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from nrnh_torchrl.core.cli import add_suite_tool_arguments, report_or_exit
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.identity import evaluation_identity, recorded_identity
from nrnh_torchrl.evaluation.metrics import pooled_successes
from nrnh_torchrl.evaluation.report import fmt, md_table, write_md_csv
from nrnh_torchrl.evaluation.stats import mean_or_none
from nrnh_torchrl.zoo.manifest import is_zoo

log = logging.getLogger(__name__)
SUITES = ("trained_env", "unseen")
# Tables 11 and 12 (the thesis gives no n; Table 12's TD3 collision rate is printed as "0.01%")
THESIS_CONTROLLED = {
    "spherenav_controlled_static": {
        "source": "Table 11",
        "sac": {"success_rate": 1.00, "collision_rate": 0.00, "mean_return": 317.25, "mean_path_length": 8.92},
        "td3": {"success_rate": 1.00, "collision_rate": 0.00, "mean_return": 316.64, "mean_path_length": 9.01},
    },
    "spherenav_controlled_dynamic": {
        "source": "Table 12",
        "sac": {"success_rate": 1.00, "collision_rate": 0.00, "mean_return": 338.85, "mean_path_length": 9.47},
        "td3": {"success_rate": 1.00, "collision_rate": 0.0001, "mean_return": 320.0, "mean_path_length": 9.17},
    },
}
# Table 13's columns per algorithm: (result key, decimals)
UNSEEN_COLUMNS = (("success_rate", 3), ("collision_rate", 3), ("mean_return", 1))
METRICS = (("success_rate", "Success rate", 3), ("collision_rate", "Collision rate", 3),
           ("mean_return", "Average reward", 2), ("mean_path_length", "Average path length (m)", 2))


@dataclass(frozen=True)
class Run:
    """A finished training run of the multirun, or a shipped agent standing for one: where its results go and what
    it trained. ``checkpoint`` is the agent's ``zoo:<name>``; None means the newest good checkpoint of ``path``."""

    path: Path
    env: str
    algo: str
    seed: int
    checkpoint: str | None = None


def finished_runs(root: Path) -> Iterator[tuple[Path, dict]]:
    """(run folder, its ``summary.json``) of every finished off-policy training run at or below ``root``."""
    for summary_path in sorted(Path(root).rglob("summary.json")):
        if "eval" in summary_path.parent.parts[len(Path(root).parts):]:  # a suite's folder, not a run
            continue
        summary = json.loads(summary_path.read_text())
        if summary.get("eval") and "algo" in summary:
            yield summary_path.parent, summary


def _one_per_setting(found: Sequence[Run], where: object) -> list[Run]:
    runs: dict[tuple[str, str, int], Run] = {}
    for run in found:
        key = (run.env, run.algo, run.seed)
        if key in runs:
            raise ConfigError(f"two runs of env={run.env} algo={run.algo} seed={run.seed} {where}: "
                              f"{runs[key].checkpoint or runs[key].path} and {run.checkpoint or run.path}; "
                              "the report compares one setting per algo and env")
        runs[key] = run
    return sorted(runs.values(), key=lambda r: (r.env, r.algo, r.seed))


def find_runs(root: Path) -> list[Run]:
    """Runs below ``root`` with a final ``summary.json``; one run per (env, algo, seed)."""
    found = [Run(path, str(summary["env"]), str(summary["algo"]), int(summary["seed"]))
             for path, summary in finished_runs(root)]
    if not found:
        raise ConfigError(f"no finished training runs below {root}; expected <run>/summary.json")
    return _one_per_setting(found, f"below {root}")


def zoo_runs(root: Path, agents: Sequence[str]) -> list[Run]:
    """Shipped agents (``zoo:<name>``) as runs whose suite results go to ``<root>/<name>/eval/<suite>/``."""
    from nrnh_torchrl.evaluation.policy_io import resolve_checkpoint

    found = []
    for agent in agents:
        if not is_zoo(agent):
            raise ConfigError(f"--agents entry {agent!r} is not a shipped agent; allowed: zoo:<name>")
        cfg = resolve_checkpoint(agent).config
        found.append(Run(Path(root) / agent.removeprefix("zoo:"), str(cfg["env"]["name"]), str(cfg["algo"]["name"]),
                         int(cfg["seed"]), agent))
    if not found:
        raise ConfigError("--agents is empty; give zoo:<name>,zoo:<name>,...")
    return _one_per_setting(found, "among --agents")


def suite_dir(run: Run, suite: str) -> Path:
    return run.path / "eval" / suite


def evaluate_runs(runs: Sequence[Run], episodes: int | None = None, workers: str | int = "auto",
                  force: bool = False, extra: Sequence[str] = (),
                  suites: Sequence[str] = SUITES) -> dict[tuple[Path, str], dict]:
    """The ``suites``' results for every run; evaluates (all in one pool) only what has no ``results.json`` yet."""
    from nrnh_torchrl.evaluation.compose import evaluate_config
    from nrnh_torchrl.evaluation.policy_io import resolve_checkpoint
    from nrnh_torchrl.evaluation.suite_run import run_suites

    overrides = [f"workers={workers}", "plots=false", *([f"episodes={episodes}"] if episodes else []), *extra]
    jobs = []
    for run in runs:
        checkpoint = run.checkpoint or resolve_checkpoint(run.path).path.resolve()  # else the newest good one
        for suite in suites:
            cfg = evaluate_config(suite, [f"checkpoint={checkpoint}", *overrides])
            if force or stale_results(suite_dir(run, suite) / "results.json", cfg):
                jobs.append((cfg, suite_dir(run, suite)))
    if jobs:
        run_suites(jobs)
    return {(run.path, suite): json.loads((suite_dir(run, suite) / "results.json").read_text())
            for run in runs for suite in suites}


def stale_results(path: Path, cfg: Mapping) -> bool:
    """Whether ``path`` lacks results of this evaluation: episodes, seed, checkpoint file and the rest of its
    identity (action selection, env params, failure rules, configurations, suite settings; evaluation/identity.py).
    Kept results of another evaluation are replaced, so say which part differs."""
    if not path.is_file():
        return True
    old = json.loads(path.read_text())
    new_identity = evaluation_identity(cfg)
    old_identity = recorded_identity(old)
    wanted = {"episodes": cfg.get("episodes") or cfg["suite"]["episodes"], "seed": cfg["seed"],
              "checkpoint": _checkpoint_key(cfg["checkpoint"]), **new_identity}
    kept = {"episodes": old.get("episodes"), "seed": old.get("seed"),
            "checkpoint": _checkpoint_key(old["checkpoint"]), **old_identity}
    differ = [k for k in wanted if wanted[k] != kept.get(k)]
    if differ:
        log.warning("replacing %s: it ran another evaluation (%s)", path,
                    "; ".join(f"{k}: {kept.get(k)!r} -> {wanted[k]!r}" for k in differ))
    return bool(differ)


def _checkpoint_key(checkpoint: object) -> str:
    return str(checkpoint) if is_zoo(str(checkpoint)) else str(Path(str(checkpoint)).resolve())


# ------------------------------------------------------------------------------------------------ tables
def seeds_cell(values: Sequence[float | None], nd: int) -> str:
    """Mean over seeds, then each seed's value."""
    vals = [v for v in values if v is not None]
    if not vals:
        return "–"
    mean = sum(vals) / len(vals)
    return fmt(mean, nd) if len(vals) == 1 else f"{fmt(mean, nd)} ({' / '.join(fmt(v, nd) for v in vals)})"


def pooled_ci(rows: Sequence[Mapping], rate: str = "success_rate") -> str:
    k, n, lo, hi = pooled_successes(rows, rate)
    return f"{k}/{n} [{lo:.3f}, {hi:.3f}]"


def _algos(runs: Sequence[Run]) -> list[str]:
    order = {"sac": 0, "td3": 1}
    return sorted({r.algo for r in runs}, key=lambda a: (order.get(a, 2), a))


def _rows(runs: Sequence[Run], results: Mapping, suite: str, config_id: str | None = None) -> list[Mapping]:
    """The result row of ``config_id`` (the suite's only one when None) of each run, in seed order."""
    out = []
    for run in runs:
        rows = results[(run.path, suite)]["configurations"]
        out.append(rows[0] if config_id is None else next(r for r in rows if r["id"] == config_id))
    return out


def controlled_table(env: str, runs: Sequence[Run], results: Mapping) -> list[str]:
    """Tables 11–12: each algorithm on its training env, beside the thesis's values."""
    algos = _algos(runs)
    thesis = THESIS_CONTROLLED.get(env, {})
    per_algo = {a: _rows([r for r in runs if r.algo == a], results, "trained_env") for a in algos}
    header = ["Metric", *(f"{a.upper()} (ours)" for a in algos),
              *(f"{a.upper()} (thesis)" for a in ("sac", "td3") if a in thesis)]
    body = []
    for key, label, nd in METRICS:
        body.append([label, *(seeds_cell([m[key] for m in per_algo[a]], nd) for a in algos),
                     *(fmt(thesis[a][key], nd) for a in ("sac", "td3") if a in thesis)])
    body.append(["Success, all seeds pooled [95 % Wilson]", *(pooled_ci(per_algo[a]) for a in algos),
                 *("–" for a in ("sac", "td3") if a in thesis)])
    body.append(["Seeds × episodes", *(f"{len(per_algo[a])} × {per_algo[a][0]['n']}" for a in algos),
                 *("n not stated" for a in ("sac", "td3") if a in thesis)])
    title = f"### {thesis.get('source', 'Controlled training')}: `{env}`"
    return [title, "", *md_table(header, body)]


def _unseen_thesis(results: Mapping, runs: Sequence[Run]) -> dict[str, dict]:
    """Table 13's SAC and TD3 columns, as the unseen suite config carries them."""
    first = results[(runs[0].path, "unseen")]
    sac = {r["id"]: r.get("thesis") or {} for r in first["configurations"]}
    td3 = (first.get("settings") or {}).get("thesis", {}).get("td3") or {}
    return {"sac": sac, "td3": td3}


def unseen_table(env: str, runs: Sequence[Run], results: Mapping) -> list[str]:
    """Table 13 for the runs trained on ``env``: per scene, SR / CR / reward of each algorithm and the thesis's."""
    algos = _algos(runs)
    thesis = _unseen_thesis(results, runs)
    ids = [r["id"] for r in results[(runs[0].path, "unseen")]["configurations"]]
    header = ["Scene", *(f"{a.upper()} {m}" for a in algos for m in ("SR", "CR", "reward")),
              *(f"thesis {a.upper()} {m}" for a in ("sac", "td3") for m in ("SR", "CR", "reward"))]
    body = []
    means: dict[tuple[str, str], list[float]] = {(a, key): [] for a in algos for key, _ in UNSEEN_COLUMNS}
    for cid in ids:
        row = [cid]
        for a in algos:
            ms = _rows([r for r in runs if r.algo == a], results, "unseen", cid)
            for key, nd in UNSEEN_COLUMNS:
                row.append(seeds_cell([m[key] for m in ms], nd))
                means[a, key].append(mean_or_none(m[key] for m in ms))
        for a in ("sac", "td3"):
            t = thesis[a].get(cid, {})
            row += [fmt(t.get(key), nd) for key, nd in UNSEEN_COLUMNS]
        body.append(row)
    mean_row = ["**mean**", *(fmt(mean_or_none(means[a, key]), nd) for a in algos for key, nd in UNSEEN_COLUMNS)]
    for a in ("sac", "td3"):
        ts = [thesis[a].get(cid, {}) for cid in ids]
        mean_row += [fmt(mean_or_none(t.get(key) for t in ts), nd) for key, nd in UNSEEN_COLUMNS]
    body.append(mean_row)
    return [f"### Table 13: unseen scenes, agents trained on `{env}`", "", *md_table(header, body)]


def csv_rows(runs: Sequence[Run], results: Mapping) -> list[dict]:
    """A row per run, suite and configuration, with the Wilson interval of each rate."""
    out = []
    for run in runs:
        for suite in SUITES:
            for row in results[(run.path, suite)]["configurations"]:
                out.append({"env": run.env, "algo": run.algo, "seed": run.seed, "suite": suite, "id": row["id"],
                            "n": row["n"], "success_rate": row["success_rate"],
                            "success_lo": row["success_ci"][0], "success_hi": row["success_ci"][1],
                            "collision_rate": row["collision_rate"], "timeout_rate": row["timeout_rate"],
                            "mean_return": row["mean_return"], "mean_length": row["mean_length"],
                            "mean_path_length": row["mean_path_length"],
                            "run_dir": run.checkpoint or str(run.path)})
    return out


def markdown(root: Path, runs: Sequence[Run], results: Mapping) -> str:
    envs = sorted({r.env for r in runs})
    frames = sorted({results[(r.path, "trained_env")]["checkpoint_frames"] for r in runs})
    lines = [f"# Algorithm selection (thesis §4.3) of `{root}`", "",
             "Deterministic actions; every run on the same evaluation episodes (random starts, seeds disjoint "
             "from training). A cell is the mean over seeds, then each seed's value (seed order "
             + ", ".join(str(s) for s in sorted({r.seed for r in runs})) + "). Checkpoint frames: "
             + ", ".join(str(f) for f in frames) + ".", ""]
    for env in envs:
        lines += [*controlled_table(env, [r for r in runs if r.env == env], results), ""]
    for env in envs:
        lines += [*unseen_table(env, [r for r in runs if r.env == env], results), ""]
    return "\n".join(lines)


def algo_selection_report(root: Path, episodes: int | None = None, workers: str | int = "auto",
                          force: bool = False, out_dir: Path | None = None,
                          extra: Sequence[str] = (), agents: Sequence[str] = ()) -> dict[str, Path]:
    """Evaluate the multirun below ``root`` (or the shipped ``agents``, their results kept below ``root``) where
    needed and write ``algo_selection.md`` / ``.csv``."""
    root = Path(root)
    if agents:
        runs = zoo_runs(root, agents)
        extra = ["trajectories=false", *extra]  # a folder of kept results: the rates, not the paths
    elif not root.is_dir():
        raise ConfigError(f"multirun dir {root} does not exist")
    else:
        runs = find_runs(root)
    results = evaluate_runs(runs, episodes, workers, force, extra)
    out = Path(out_dir) if out_dir is not None else root
    return write_md_csv(out, "algo_selection", markdown(root, runs, results), csv_rows(runs, results))


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("multirun_dir", type=Path)
    parser.add_argument("--episodes", type=int, default=None, help="episodes per configuration (suite default)")
    parser.add_argument("--agents", default="", help="comma-separated zoo:<name>: report on these shipped agents, "
                        "their suite results kept below multirun_dir")
    add_suite_tool_arguments(parser, "the multirun dir")
    args = parser.parse_args(argv)
    return report_or_exit(lambda: algo_selection_report(args.multirun_dir, args.episodes, args.workers, args.force,
                                                        args.out, args.overrides,
                                                        [a for a in args.agents.split(",") if a]))


if __name__ == "__main__":
    sys.exit(main())
