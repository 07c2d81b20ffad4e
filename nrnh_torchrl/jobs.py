"""What ``train.py`` does, by the top-level ``job`` key: ``train`` (one run) or a registered experiment job.

Experiment presets (``+experiment=...``) that need more than one run — a table over several methods and
seeds — set ``job`` to their own entry here instead of adding branches to the training pipeline.
"""

from __future__ import annotations

from collections.abc import Callable

from omegaconf import DictConfig

from nrnh_torchrl.registry import Registry

Job = Callable[[DictConfig], object]
JOBS: Registry[Job] = Registry("job")


@JOBS.register("train")
def train_job(cfg: DictConfig) -> dict:
    from nrnh_torchrl.pipeline import run

    return run(cfg)


def job_name(cfg: DictConfig) -> str:
    """``job``, with ``auto`` meaning the tri-fold pipeline on the car envs and one training run elsewhere."""
    job = cfg.get("job", "train")
    if job != "auto":
        return job
    if cfg.get("resume"):  # a resumed run is whatever its folder holds, whatever the defaults now say
        from pathlib import Path

        path = Path(str(cfg.resume)).expanduser()
        run_dir = path if path.is_dir() else path.parent.parent
        return "trifold" if (run_dir / "trifold_config.json").is_file() else "train"
    return "trifold" if cfg.env.get("family") == "car" else "train"


def run_job(cfg: DictConfig) -> object:
    return JOBS.get(job_name(cfg))(cfg)


from nrnh_torchrl.experiments import ur3_table3  # noqa: E402,F401  (registers the "ur3_table3" job)  isort:skip


def _register_jobs() -> None:
    """Import the modules whose jobs register themselves (kept last to avoid import cycles)."""
    from nrnh_torchrl import curriculum  # noqa: F401


_register_jobs()
from nrnh_torchrl import perception_job  # noqa: E402,F401  (registers the "perception" job)  isort:skip
from nrnh_torchrl import trifold  # noqa: E402,F401  (registers the "trifold" job)  isort:skip
from nrnh_torchrl.experiments import nrnh_table6  # noqa: E402,F401  (registers "nrnh_table6")  isort:skip
