"""Batched evaluation: K envs per worker in lockstep against one env per worker.

Part 1 (ratio, measured in this run): the same configuration's episodes evaluated with ``envs_per_worker`` = 1
and = K, alternating repeats; prints env steps/s of each and their ratio. Part 2 (``--study``): the full
generalisation study (``zero_shot``, ``warm_up``, ``stress_sweep`` at their default episode counts) through
``run_suites`` (evaluate.py's runner, the three suites in one pool of ``workers`` processes, warm-up tasks first),
and its wall time against a 20-minute target.

    python benchmarks/eval_batching.py --checkpoint <run dir> [--episodes 24] [--k 8] [--repeats 2] [--study]
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

import torch

from nrnh_torchrl.evaluation.batched import spare_envs
from nrnh_torchrl.evaluation.compose import evaluate_config
from nrnh_torchrl.evaluation.config_eval import evaluate_policy
from nrnh_torchrl.evaluation.failures import FailureRules
from nrnh_torchrl.evaluation.policy_io import resolve_checkpoint, restore_agent
from nrnh_torchrl.evaluation.suite_run import run_suites
from nrnh_torchrl.evaluation.suites import expand_suite

STUDY = ("zero_shot", "warm_up", "stress_sweep")


def steps_per_second(ckpt_path: str, config_id: str, episodes: int, k: int) -> tuple[float, float]:
    """(env steps/s, success rate) of ``episodes`` episodes of one zero-shot configuration with ``k`` envs."""
    ckpt = resolve_checkpoint(ckpt_path)
    suite = expand_suite(evaluate_config("zero_shot", [])["suite"], 99, episodes, [config_id], None,
                         checkpoint_env=ckpt.config["env"])
    entry = suite.entries[0]
    agent = restore_agent(ckpt, entry.env, entry.seed)
    try:
        with spare_envs(entry.env, ckpt.config.get("reward"), k, episodes) as spares:
            t0 = time.perf_counter()
            stats, _ = evaluate_policy(agent.env, agent.policy, episodes, entry.seed, FailureRules(),
                                       agent.term_names, spares)
            wall = time.perf_counter() - t0
    finally:
        agent.env.close()
    steps = sum(row["length"] for row in stats["episodes"])
    return steps / wall, stats["success_rate"]


def study(ckpt_path: str, k: int) -> float:
    """Wall time (s) of the full study, its three suites sharing one pool of worker processes (``run_suites``)."""
    with tempfile.TemporaryDirectory() as out:
        overrides = [f"checkpoint={ckpt_path}", f"envs_per_worker={k}", "plots=false"]
        jobs = [(evaluate_config(name, overrides), Path(out) / name) for name in STUDY]
        results = run_suites(jobs)
    for r in results:
        print(f"  {r['suite']:<13} {len(r['configurations']):>3} configurations, "
              f"{sum(c['wall_time_s'] for c in r['configurations']):8.1f} s of worker time", flush=True)
    return results[0]["wall_time_s"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--checkpoint", required=True)
    parser.add_argument("--config", default="ZS-D1", help="zero-shot configuration id for the ratio")
    parser.add_argument("--episodes", type=int, default=24)
    parser.add_argument("--k", type=int, default=8)
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--study", action="store_true")
    args = parser.parse_args()
    torch.set_num_threads(1)
    print(f"load average {os.getloadavg()[0]:.2f}, {os.cpu_count()} cores, checkpoint {args.checkpoint}")
    rates: dict[int, list[float]] = {1: [], args.k: []}
    for _ in range(args.repeats):
        for k in rates:
            sps, sr = steps_per_second(args.checkpoint, args.config, args.episodes, k)
            rates[k].append(sps)
    one, many = statistics.median(rates[1]), statistics.median(rates[args.k])
    print(f"| envs per worker | env steps/s ({args.config}, {args.episodes} episodes, one process) |\n|---|---|")
    print(f"| 1 | {one:.0f} |\n| {args.k} | {many:.0f} |\nratio {many / one:.2f}x (success {sr:.2f} both ways)")
    if args.study:
        t0 = time.perf_counter()
        pool = study(args.checkpoint, args.k)
        total = time.perf_counter() - t0
        print(f"full study: {pool / 60:.1f} min in the pool ({total / 60:.1f} min with set-up and reports); "
              f"target <= 20 min: {'met' if total <= 1200 else 'NOT met'}")


if __name__ == "__main__":
    main()
