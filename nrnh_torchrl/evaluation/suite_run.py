"""``evaluate.py``: run a generalisation suite on a checkpoint and write results, tables and figures.

Output folder: ``results.json`` (every configuration with its episodes, failure counts, seeds and the suite's
wall time), ``results.csv``, ``report.md``, ``trajectories/*.npz`` and ``plots/*.png``.
"""

from __future__ import annotations

import json
import logging
import os
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.core.learner import set_threads
from nrnh_torchrl.core.run_logger import hydra_run_dir, make_logger
from nrnh_torchrl.evaluation.config_eval import EvalTask, WarmUpTask, run_evaluation_task
from nrnh_torchrl.evaluation.critic_guided import ActionSelection
from nrnh_torchrl.evaluation.failures import FailureRules
from nrnh_torchrl.evaluation.identity import evaluation_identity
from nrnh_torchrl.evaluation.parallel import map_tasks, resolve_workers
from nrnh_torchrl.evaluation.policy_io import LoadedCheckpoint, check_compatible, observation_layout, resolve_checkpoint
from nrnh_torchrl.evaluation.report import phases, write_report
from nrnh_torchrl.evaluation.suites import EVAL_SEED_BASE, Suite, expand_suite
from nrnh_torchrl.zoo.manifest import entry as zoo_entry
from nrnh_torchrl.zoo.manifest import is_zoo

log = logging.getLogger(__name__)
WARM_UP_KEYS = ("gradient_steps", "replay_start", "fill_frames", "utd_ratio", "frames_per_batch", "update_obs_norm",
                "fast_losses")


FineTune = Callable[[WarmUpTask], dict]


def _tasks(suite: Suite, cfg: Mapping, checkpoint: str, out_dir: Path, selection: ActionSelection,
           fine_tune: FineTune | None) -> list:
    rules = FailureRules.from_cfg(cfg.get("failures"))
    batch = cfg.get("envs_per_worker", 8)
    if isinstance(batch, bool) or not isinstance(batch, int) or batch < 1:
        raise ConfigError(f"envs_per_worker={batch!r} is invalid; allowed: an integer >= 1")
    common = dict(checkpoint=checkpoint, episodes=suite.episodes, out_dir=str(out_dir), rules=rules,
                  save_trajectories=bool(cfg.get("trajectories", True)), envs_per_worker=batch,
                  selection=selection)
    if suite.kind == "warm_up":
        if fine_tune is None:
            raise ConfigError(f"suite={suite.name} fine-tunes the agent, which needs the training loop: "
                              "run it with evaluate.py")
        settings = {k: suite.settings.get(k) for k in WARM_UP_KEYS}
        return [WarmUpTask(entry=e, settings=settings, fine_tune=fine_tune, **common) for e in suite.entries]
    return [EvalTask(entry=e, **common) for e in suite.entries]


def _log_metrics(cfg: Mapping, out_dir: Path, result: Mapping) -> None:
    logger = make_logger(cfg["logger"], out_dir, f"eval_{result['suite']}")
    try:
        for k, row in enumerate(result["configurations"]):
            for phase, m in phases(row):
                prefix = f"{result['suite']}/{row['id']}/" + (f"{phase}/" if phase else "")
                logger.log({f"{prefix}{key}": m[key]
                            for key in ("success_rate", "collision_rate", "timeout_rate", "mean_return")}, step=k)
    finally:
        logger.close()


@dataclass
class _Prepared:
    """One suite, expanded and checked, with its worker tasks."""

    cfg: Mapping
    suite: Suite
    ckpt: LoadedCheckpoint
    tasks: list
    out_dir: Path


def _refuse_foreign_zoo_agent(cfg: Mapping, target: str) -> None:
    """A shipped agent that is not an off-policy SphereNav agent (a car or UR3 agent): one line naming the
    observation it reads and the one the suite's envs give, before any worker starts."""
    found = zoo_entry(target)
    if found.kind == "offpolicy":
        return
    try:
        suite = expand_suite(cfg["suite"], cfg["seed"], cfg.get("episodes"), cfg.get("only"), cfg.get("env_params"),
                             checkpoint_env=None)
        shape = f"shape {observation_layout(suite.entries[0].env, None)[0]}" if suite.entries else "no envs"
    except (ConfigError, KeyError, TypeError, ValueError):
        shape = "SphereNav observations"
    raise CheckpointError(f"checkpoint={target} is a {found.record.get('work')} {found.kind} agent reading "
                          f"observations {found.record.get('observation')}; suite {cfg['suite'].get('name')}'s envs "
                          f"give {shape}")


def _prepare(cfg: Mapping, out_dir: Path, fine_tune: FineTune | None) -> _Prepared:
    if is_zoo(str(cfg.get("checkpoint"))):
        _refuse_foreign_zoo_agent(cfg, str(cfg["checkpoint"]))
    ckpt = resolve_checkpoint(cfg.get("checkpoint"))
    suite = expand_suite(cfg["suite"], cfg["seed"], cfg.get("episodes"), cfg.get("only"), cfg.get("env_params"),
                         checkpoint_env=ckpt.config["env"])
    if not suite.entries:
        raise ConfigError(f"suite {suite.name!r} has no configurations to run")
    for entry in suite.entries:
        check_compatible(ckpt, entry.env)
    train_cfg = ckpt.config
    selection = ActionSelection.from_cfg(cfg.get("action_selection"))
    if selection.kind == "critic" and train_cfg["algo"]["name"] != "sac":
        # here, before any worker starts: a late refusal would discard the suites of a batch already evaluated
        raise ConfigError(f"action_selection.kind=critic needs a SAC checkpoint (twin critics); {ckpt.path} was "
                          f"trained with algo={train_cfg['algo']['name']}")
    if int(train_cfg["seed"]) + int(train_cfg["eval"]["seed_offset"]) >= EVAL_SEED_BASE:
        log.warning("training seeds of %s reach %d: they may overlap the evaluation seeds", ckpt.path, EVAL_SEED_BASE)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    tasks = _tasks(suite, cfg, str(ckpt.path.resolve()), out_dir, selection, fine_tune)
    return _Prepared(cfg, suite, ckpt, tasks, out_dir)


def run_task(task: EvalTask | WarmUpTask) -> dict:
    """Run one worker task of any suite kind."""
    return task.fine_tune(task) if isinstance(task, WarmUpTask) else run_evaluation_task(task)


def _finish(prep: _Prepared, rows: list[dict], workers: int, wall: float) -> dict:
    cfg, suite, ckpt, out_dir = prep.cfg, prep.suite, prep.ckpt, prep.out_dir
    train_cfg = ckpt.config
    result = {
        "suite": suite.name, "kind": suite.kind, "checkpoint_frames": ckpt.frames,
        # a shipped agent by its name (the zoo's files move with the repository), any other by its file
        "checkpoint": str(cfg["checkpoint"]) if is_zoo(str(cfg.get("checkpoint"))) else str(ckpt.path),
        "trained_env": train_cfg["env"]["name"], "algo": train_cfg["algo"]["name"], "seed": cfg["seed"],
        "agent_seed": train_cfg["seed"],
        "episodes": suite.episodes, "workers": workers, "envs_per_worker": prep.tasks[0].envs_per_worker,
        "wall_time_s": wall, "settings": suite.settings, "configurations": rows,
        "action_selection": asdict(prep.tasks[0].selection), "env_params": cfg.get("env_params"),
        "identity": evaluation_identity(cfg),
    }
    tmp = out_dir / "results.json.tmp"
    tmp.write_text(json.dumps(result, indent=1) + "\n")
    os.replace(tmp, out_dir / "results.json")
    write_report(result, out_dir)
    if cfg.get("plots", True):
        from nrnh_torchrl.evaluation.plots import suite_plots  # matplotlib only when figures are wanted

        recorded = cfg.get("trajectories", True)
        suite_plots(result, out_dir, int(cfg.get("plot_episodes", 4)) if recorded else 0)
        if recorded and int(cfg.get("gif_episodes", 0)) > 0:
            from nrnh_torchrl.evaluation.animate import suite_gifs

            suite_gifs(result, out_dir, int(cfg["gif_episodes"]))
    if cfg.get("logger") and cfg["logger"].get("backend", "none") != "none":
        _log_metrics(cfg, out_dir, result)
    return result


def run_suite(cfg: Mapping, out_dir: Path, fine_tune: FineTune | None = None) -> dict:
    """Evaluate every configuration of ``cfg["suite"]`` with the agent of ``cfg["checkpoint"]``."""
    return run_suites([(cfg, out_dir)], fine_tune)[0]


def run_suites(jobs: Sequence[tuple[Mapping, Path]], fine_tune: FineTune | None = None) -> list[dict]:
    """Several suites through one worker pool (``workers`` of the first config), longest tasks first.

    Why one pool: a warm-up configuration (10 000 gradient steps) takes several times an evaluation one, so
    running suites one after another leaves a core idle at the end of each; here the warm-up tasks start first
    and the short ones fill in around them. Each suite's ``wall_time_s`` is then the whole pool's.
    """
    preps = [_prepare(cfg, out, fine_tune) for cfg, out in jobs]
    tasks = [(i, k, t) for i, p in enumerate(preps) for k, t in enumerate(p.tasks)]
    tasks.sort(key=lambda item: not isinstance(item[2], WarmUpTask))  # stable: warm-up first, order kept
    workers = resolve_workers(jobs[0][0].get("workers", "auto"), len(tasks))
    set_threads(1)
    t0 = time.perf_counter()
    done = map_tasks(run_task, [t for _, _, t in tasks], workers)
    wall = time.perf_counter() - t0
    rows: list[list[dict | None]] = [[None] * len(p.tasks) for p in preps]
    for (i, k, _), row in zip(tasks, done, strict=True):
        rows[i][k] = row
    return [_finish(p, r, workers, wall) for p, r in zip(preps, rows, strict=True)]


def console_table(result: Mapping) -> str:
    lines = ["", f"Suite {result['suite']} ({result['episodes']} episodes per configuration, "
             f"{result['workers']} workers, {result['wall_time_s']:.1f} s)",
             f"{'config':<12}{'phase':<8}{'n':>5}{'SR':>7}{'95% CI':>17}{'CR':>7}{'TO':>7}{'return':>10}"]
    for row in result["configurations"]:
        for phase, m in phases(row):
            lo, hi = m["success_ci"]
            lines.append(f"{row['id']:<12}{phase:<8}{m['n']:>5}{m['success_rate']:>7.3f}{f'[{lo:.3f}, {hi:.3f}]':>17}"
                         f"{m['collision_rate']:>7.3f}{m['timeout_rate']:>7.3f}{m['mean_return']:>10.2f}")
    return "\n".join(lines)


def evaluate_job(cfg: DictConfig, fine_tune: FineTune | None = None) -> dict:
    """The body of ``evaluate.py``: resolve the config, run the suite in Hydra's run folder, print a table."""
    plain = OmegaConf.to_container(cfg, resolve=True)
    out_dir = hydra_run_dir()
    result = run_suite(plain, out_dir, fine_tune)
    print(console_table(result), flush=True)
    print(f"results: {out_dir}", flush=True)
    return result
