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


def run_job(cfg: DictConfig) -> object:
    return JOBS.get(cfg.get("job", "train"))(cfg)
