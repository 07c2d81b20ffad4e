"""``run(cfg)``: build env, algorithm, logger and phase from the config; resume; write the summary."""

from __future__ import annotations

import logging
import time
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from nrnh_torchrl.algorithms import build_algorithm
from nrnh_torchrl.checkpoint import resolve_resume
from nrnh_torchrl.config_check import check_config
from nrnh_torchrl.envs import make_env, reward_term_names
from nrnh_torchrl.errors import CheckpointError
from nrnh_torchrl.learner import set_threads
from nrnh_torchrl.offpolicy import OffPolicyPhase
from nrnh_torchrl.rng import seed_everything
from nrnh_torchrl.run_logger import make_logger
from nrnh_torchrl.summary import results_table, write_summary

log = logging.getLogger(__name__)


def hydra_run_dir() -> Path:
    """The Hydra run folder of this job, or ./outputs/manual outside Hydra."""
    try:
        from hydra.core.hydra_config import HydraConfig

        return Path(HydraConfig.get().runtime.output_dir)
    except ValueError:
        path = Path("outputs/manual")
        path.mkdir(parents=True, exist_ok=True)
        return path


def _as_plain(cfg: DictConfig) -> dict:
    return OmegaConf.to_container(cfg, resolve=True)


def run(cfg: DictConfig, run_dir: Path | None = None) -> dict:
    """Train (or resume) one run and return its summary (also written to ``<run dir>/summary.json``)."""
    resume_state = None
    if cfg.get("resume"):
        run_dir, ckpt_path, resume_state = resolve_resume(cfg.resume)
        plain = dict(resume_state["config"])
        plain["resume"] = str(cfg.resume)
        log.info("resuming %s from %s (%d frames)", run_dir, ckpt_path, resume_state["progress"]["frames"])
    else:
        run_dir = Path(run_dir) if run_dir is not None else hydra_run_dir()
        plain = _as_plain(cfg)
    check_config(plain)
    run_dir.mkdir(parents=True, exist_ok=True)
    set_threads(plain["threads"])
    seed = int(plain["seed"])
    seed_everything(seed)
    env_cfg, reward_cfg = plain["env"], plain.get("reward")
    intended = env_cfg.get("intended_reward")
    if intended and reward_cfg and reward_cfg.get("name") != intended:
        log.warning("env=%s is meant for reward=%s, running with reward=%s", env_cfg["name"], intended,
                    reward_cfg.get("name"))
    train_env = make_env(env_cfg, reward_cfg, seed, plain["obs_norm"])
    eval_env = make_env(env_cfg, reward_cfg, seed + int(plain["eval"]["seed_offset"]), plain["obs_norm"])
    logger = None
    try:
        parts = build_algorithm(plain["algo"], train_env)
        exp_name = f"{env_cfg['name']}_{plain['algo']['name']}_s{seed}"
        logger = make_logger(plain["logger"], run_dir, exp_name)
        phase = OffPolicyPhase(plain, run_dir, train_env, eval_env, parts, logger, reward_term_names(train_env))
        if resume_state is not None:
            try:
                phase.load_state_dict(resume_state)
            except (RuntimeError, KeyError, ValueError) as exc:
                raise CheckpointError(f"checkpoint {ckpt_path} does not match this config: {exc}") from exc
        t0 = time.perf_counter()
        result = phase.run()
        summary = {
            "env": env_cfg["name"],
            "algo": plain["algo"]["name"],
            "reward": (reward_cfg or {}).get("name"),
            "seed": seed,
            "frames": phase.progress.frames,
            "episodes": phase.progress.episodes,
            "updates": phase.learner.updates,
            "wall_time_s": time.perf_counter() - t0,
            "eval": result["final_eval"],
            "eval_history": phase.progress.eval_history,
            "checkpoints": list(phase.checkpoints_written),
            "run_dir": str(run_dir),
            "resumed_from": str(cfg.resume) if cfg.get("resume") else None,
        }
        write_summary(run_dir, summary)
        print(results_table(summary), flush=True)
        return summary
    finally:
        if logger is not None:
            logger.close()
        for env in (train_env, eval_env):
            if not env.is_closed:
                env.close()
