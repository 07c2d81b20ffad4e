"""Evaluate one suite configuration: the per-configuration metrics, failure counts and saved trajectories.

:func:`run_evaluation_task` is what a worker process runs: it rebuilds env and agent from the checkpoint
path itself, so a task is a small picklable description.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

import gymnasium as gym
from tensordict.nn import TensorDictModuleBase
from torchrl.envs import EnvBase

from nrnh_torchrl.core.envs import episode_step_limit, gym_unwrapped
from nrnh_torchrl.evaluation.batched import episode_seeds, play_batched, spare_envs
from nrnh_torchrl.evaluation.critic_guided import MEAN, ActionSelection
from nrnh_torchrl.evaluation.direct import DirectPolicy
from nrnh_torchrl.evaluation.failures import FailureRules, classify_failure, count_failures
from nrnh_torchrl.evaluation.metrics import Episode, summarize
from nrnh_torchrl.evaluation.policy_io import resolve_checkpoint, restore_agent
from nrnh_torchrl.evaluation.suites import SuiteEntry
from nrnh_torchrl.evaluation.trajectories import Trajectory, save_trajectories

TRAJECTORY_DIR = "trajectories"


@dataclass(frozen=True)
class EvalTask:
    """Evaluate ``entry`` for ``episodes`` episodes with the agent of ``checkpoint``; results under ``out_dir``."""

    checkpoint: str
    entry: SuiteEntry
    episodes: int
    out_dir: str
    rules: FailureRules = FailureRules()
    save_trajectories: bool = True
    envs_per_worker: int = 8
    selection: ActionSelection = MEAN


@dataclass(frozen=True)
class WarmUpTask:
    """Before / fine-tune / after for one warm-up configuration; ``settings`` are the suite's warm-up keys.

    ``fine_tune`` runs it (a module-level function, so the task pickles to a worker): the fine-tuning loop is
    training, which this evaluation library does not import; ``evaluate.py`` supplies it.
    """

    checkpoint: str
    entry: SuiteEntry
    episodes: int
    out_dir: str
    settings: dict = field(default_factory=dict)
    rules: FailureRules = FailureRules()
    save_trajectories: bool = True
    envs_per_worker: int = 8
    selection: ActionSelection = MEAN
    fine_tune: Callable[[WarmUpTask], dict] | None = None


def episode_metrics(pairs: Sequence[tuple[Episode, Trajectory]], rules: FailureRules) -> dict:
    """Rates with Wilson intervals, means, path length, failure counts and a row per episode."""
    stats = summarize([e for e, _ in pairs])
    rows = []
    for i, (ep, traj) in enumerate(pairs):
        kind = classify_failure(ep.outcome, traj.hit, traj.positions, traj.goal_distance, traj.success_radius, rules)
        rows.append({"index": i, "outcome": ep.outcome, "return": ep.ret, "length": ep.length, "hit": traj.hit,
                     "path_length": traj.path_length, "failure": kind})
    stats["mean_path_length"] = sum(r["path_length"] for r in rows) / len(rows) if rows else 0.0
    stats["failures"] = count_failures(r["failure"] for r in rows)
    stats["episodes"] = rows
    return stats


def evaluate_policy(
    env: EnvBase, policy: TensorDictModuleBase, episodes: int, seed: int, rules: FailureRules,
    term_names: Sequence[str] = (), spares: Sequence[gym.Env] = (),
) -> tuple[dict, list[Trajectory]]:
    """Deterministic recorded episodes of ``policy`` on ``env`` (plus ``spares``, simulators of the same config,
    stepped alongside), each reset with its seed from ``seed``: (metrics, trajectories)."""
    pairs = play_batched([gym_unwrapped(env), *spares], DirectPolicy.for_env(policy, env),
                         episode_seeds(seed, episodes), term_names, episode_step_limit(env))
    return episode_metrics(pairs, rules), [t for _, t in pairs]


def entry_fields(entry: SuiteEntry) -> dict:
    """What a result row says about its configuration (everything but the full env config)."""
    return {k: v for k, v in asdict(entry).items() if k != "env"}


def write_trajectories(out_dir: str | Path, name: str, trajectories: Sequence[Trajectory]) -> str:
    return str(save_trajectories(Path(out_dir) / TRAJECTORY_DIR / f"{name}.npz", trajectories))


def run_evaluation_task(task: EvalTask) -> dict:
    """Evaluate one configuration (runs in a worker process)."""
    t0 = time.perf_counter()
    entry = task.entry
    ckpt = resolve_checkpoint(task.checkpoint)
    agent = restore_agent(ckpt, entry.env, entry.seed, selection=task.selection)
    try:
        with spare_envs(entry.env, ckpt.config.get("reward"), task.envs_per_worker, task.episodes) as spares:
            stats, trajectories = evaluate_policy(agent.env, agent.policy, task.episodes, entry.seed, task.rules,
                                                  agent.term_names, spares)
    finally:
        agent.env.close()
    path = write_trajectories(task.out_dir, entry.id, trajectories) if task.save_trajectories else None
    return {**entry_fields(entry), **stats, "trajectories": path, "wall_time_s": time.perf_counter() - t0}
