"""``run(cfg)``: validate, seed, pick the runner for ``algo.kind``, resume, and write the summary."""

from __future__ import annotations

import logging
import time
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from nrnh_torchrl.core.checkpoint import resolve_resume
from nrnh_torchrl.core.config_check import check_config, learner_device
from nrnh_torchrl.core.learner import set_threads
from nrnh_torchrl.core.rng import seed_everything
from nrnh_torchrl.core.run_logger import hydra_run_dir, refuse_occupied_run_dir, run_lock, trim_csv_logs
from nrnh_torchrl.core.runners import RUNNERS
from nrnh_torchrl.core.summary import results_table, write_summary

log = logging.getLogger(__name__)


def _warn_ignored_overrides() -> None:
    """A resumed run uses its checkpoint's config (but learns on the ``device`` its command names): say which
    command-line overrides that leaves unused."""
    try:
        from hydra.core.hydra_config import HydraConfig

        task = [o for o in HydraConfig.get().overrides.task if not o.startswith(("resume=", "device="))]
    except ValueError:
        return
    if task:
        log.warning("resume uses the checkpoint's config; these overrides are ignored: %s", " ".join(task))


def run(cfg: DictConfig, run_dir: Path | None = None) -> dict:
    """Train (or resume) one run and return its summary (also written to ``<run dir>/summary.json``)."""
    resume = None
    if cfg.get("resume"):
        run_dir, ckpt_path, state = resolve_resume(cfg.resume)
        plain = dict(state["config"])
        plain["resume"] = str(cfg.resume)
        plain["device"] = cfg.get("device", "cpu")  # where this process learns (a machine's, not the run's)
        resume = {"path": ckpt_path, "state": state}
        _warn_ignored_overrides()
        log.info("resuming %s from %s (%d frames)", run_dir, ckpt_path, state["progress"]["frames"])
    else:
        run_dir = Path(run_dir) if run_dir is not None else hydra_run_dir()
        plain = OmegaConf.to_container(cfg, resolve=True)
    check_config(plain)
    if resume is None:
        refuse_occupied_run_dir(run_dir)
    runner = RUNNERS.get(plain["algo"].get("kind", "offpolicy"))
    with run_lock(run_dir):
        if resume is not None and trim_csv_logs(run_dir, int(resume["state"]["progress"]["frames"])):
            log.info("CSV logs cut back to the checkpoint's %d frames", resume["state"]["progress"]["frames"])
        set_threads(plain["threads"])
        seed_everything(int(plain["seed"]))
        env_cfg, reward_cfg = plain["env"], plain.get("reward")
        intended = env_cfg.get("intended_reward")
        if intended and reward_cfg and reward_cfg.get("name") != intended:
            log.warning("env=%s is meant for reward=%s, running with reward=%s", env_cfg["name"], intended,
                        reward_cfg.get("name"))
        t0 = time.perf_counter()
        result = runner(plain, run_dir, resume)
        summary = {
            "env": env_cfg["name"],
            "algo": plain["algo"]["name"],
            "reward": (reward_cfg or {}).get("name"),
            "seed": int(plain["seed"]),
            "device": str(learner_device(plain)),
            **result,
            "wall_time_s": time.perf_counter() - t0,
            "run_dir": str(run_dir),
            "resumed_from": plain.get("resume"),
        }
        write_summary(run_dir, summary)
        print(results_table(summary), flush=True)
        return summary
