"""Training runners by kind: ``algo.kind`` picks one (default ``offpolicy``).

A runner gets the plain config, the run folder and an optional resume state, and returns the run's
result fields; :func:`nrnh_torchrl.core.pipeline.run` adds the common ones and writes ``summary.json``.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from functools import partial
from pathlib import Path

from nrnh_torchrl.algorithms import build_algorithm
from nrnh_torchrl.core.checkpoint import restore_or_raise
from nrnh_torchrl.core.config_check import learner_device
from nrnh_torchrl.core.envs import UnbatchedView, make_env, reward_term_names
from nrnh_torchrl.core.offpolicy import OffPolicyPhase
from nrnh_torchrl.core.registry import Registry
from nrnh_torchrl.core.run_logger import exp_name, make_logger
from nrnh_torchrl.core.tabular import run_tabular

log = logging.getLogger(__name__)

Runner = Callable[[dict, Path, "dict | None"], dict]
RUNNERS: Registry[Runner] = Registry("algo.kind")
RUNNERS.register("tabular")(run_tabular)


@RUNNERS.register("offpolicy")
def run_offpolicy(plain: dict, run_dir: Path, resume: dict | None) -> dict:
    """Collector + replay + registry algorithm, evaluated deterministically on separate seeds."""
    env_cfg, reward_cfg, seed = plain["env"], plain.get("reward"), int(plain["seed"])
    train_env = make_env(env_cfg, reward_cfg, seed, plain["obs_norm"], num_envs=int(plain["train"].get("num_envs", 1)))
    eval_env = make_env(env_cfg, reward_cfg, seed + int(plain["eval"]["seed_offset"]), plain["obs_norm"],
                        frozen_norm=True)
    logger = None
    try:
        parts = build_algorithm(plain["algo"], UnbatchedView(train_env), learner_device(plain))
        resume_step = None if resume is None else int(resume["state"]["progress"]["frames"])
        logger = make_logger(plain["logger"], run_dir, exp_name(plain), resume_step)
        phase = OffPolicyPhase(plain, run_dir, train_env, eval_env, parts, logger, reward_term_names(train_env),
                               env_factory=partial(make_env, env_cfg, reward_cfg, seed, plain["obs_norm"]))
        restore_or_raise(phase.load_state_dict, resume)
        result = phase.run()
        return {
            "frames": phase.progress.frames,
            "episodes": phase.progress.episodes,
            "updates": phase.learner.updates,
            "eval": result["final_eval"],
            "eval_history": phase.progress.eval_history,
            "checkpoints": list(phase.checkpoints_written),
        }
    finally:
        if logger is not None:
            logger.close()
        for env in (train_env, eval_env):
            if not env.is_closed:
                env.close()


@RUNNERS.register("trifold")
def run_trifold_only(plain: dict, run_dir: Path, resume: dict | None) -> dict:
    """algo=nrnh is the tri-fold pipeline's DRL phase; a plain training run cannot drive it."""
    from nrnh_torchrl.core.errors import ConfigError

    raise ConfigError(f"algo={plain['algo']['name']!r} runs only in the tri-fold pipeline on the car envs "
                      f"(env=car_static_a ...); with env={plain['env']['name']!r} pick algo=sac, td3, ddpg, dqn, ...")

