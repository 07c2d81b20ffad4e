"""What ``train.py`` does, by the top-level ``job`` key: one explicit table of job name -> entry function.

``train`` is one training run; experiment presets (``+experiment=...``) that need more than one run — a gated
curriculum, a table over several methods and seeds, the perception databases — set ``job`` to their own entry.
Every job is listed here, and no module registers itself, so importing a work package never imports this table.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.pipeline import run as train_run
from nrnh_torchrl.core.registry import Registry
from nrnh_torchrl.core.run_logger import hydra_run_dir
from nrnh_torchrl.evaluation.suite_run import console_table, evaluate_job
from nrnh_torchrl.nrnh.perception.job import perception_job
from nrnh_torchrl.nrnh.robustness import is_car_agent, run_car_suite
from nrnh_torchrl.nrnh.table6 import nrnh_table6_job
from nrnh_torchrl.nrnh.trifold import trifold_job
from nrnh_torchrl.spherenav.curriculum import STATE_FILE as CURRICULUM_STATE_FILE
from nrnh_torchrl.spherenav.curriculum import curriculum_job
from nrnh_torchrl.spherenav.finetune import run_warm_up_task
from nrnh_torchrl.ur3.table3 import ur3_table3_job

Job = Callable[[DictConfig], object]
JOBS: Registry[Job] = Registry.of("job", {
    "train": train_run,
    "trifold": trifold_job,
    "perception": perception_job,
    "nrnh_table6": nrnh_table6_job,
    "curriculum": curriculum_job,
    "ur3_table3": ur3_table3_job,
})


def job_name(cfg: DictConfig) -> str:
    """``job``, with ``auto`` meaning the tri-fold pipeline on the car envs and one training run elsewhere."""
    job = cfg.get("job", "train")
    if job != "auto":
        return job
    if cfg.get("resume"):  # a resumed run is whatever its folder holds, whatever the defaults now say
        path = Path(str(cfg.resume)).expanduser()
        run_dir = path if path.is_dir() else path.parent.parent
        if (run_dir / CURRICULUM_STATE_FILE).is_file():
            return "curriculum"
        return "trifold" if (run_dir / "trifold_config.json").is_file() else "train"
    return "trifold" if cfg.env.get("family") == "car" else "train"


def run_job(cfg: DictConfig) -> object:
    if cfg.get("resume") == "":  # `resume=` typed without a value would otherwise start a fresh default run
        raise ConfigError("resume= is empty; expected a run folder or a checkpoint file (resume=<run dir>)")
    return JOBS.get(job_name(cfg))(cfg)


def evaluate(cfg: DictConfig) -> dict:
    """The body of ``evaluate.py``: a suite run, with the warm-up suite's fine-tuning supplied from here; a shipped
    NRNH-AR car agent runs its suite on the car (CNN2 in the loop) instead."""
    # a suite on the agent's own env (base: checkpoint); any other suite's envs are refused by evaluate_job, which
    # names the observation the agent reads and the one they give
    if is_car_agent(cfg.get("checkpoint")) and cfg.suite.get("base") == "checkpoint":
        plain = OmegaConf.to_container(cfg, resolve=True)
        out_dir = hydra_run_dir()
        result = run_car_suite(plain, out_dir)
        print(console_table(result), flush=True)
        print(f"results: {out_dir}", flush=True)
        return result
    return evaluate_job(cfg, fine_tune=run_warm_up_task)
