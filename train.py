"""Train an agent: ``python train.py env=spherenav_stage1 algo=sac`` (see README for the config groups)."""

from __future__ import annotations

import sys

import hydra
from omegaconf import DictConfig

from nrnh_torchrl.errors import CheckpointError, ConfigError


@hydra.main(version_base="1.3", config_path="conf", config_name="train")
def main(cfg: DictConfig) -> None:
    from nrnh_torchrl.jobs import run_job

    try:
        run_job(cfg)
    except (ConfigError, CheckpointError) as exc:
        print(f"error: {exc}", file=sys.stderr, flush=True)
        sys.exit(2)


if __name__ == "__main__":
    main()
