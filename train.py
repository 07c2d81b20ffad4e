"""Train an agent: ``python train.py env=spherenav_stage1 algo=sac`` (see README for the config groups)."""

from __future__ import annotations

import hydra
from omegaconf import DictConfig


@hydra.main(version_base="1.3", config_path="conf", config_name="train")
def main(cfg: DictConfig) -> None:
    from nrnh_torchrl.core.cli import run_or_exit
    from nrnh_torchrl.jobs import run_job

    run_or_exit(run_job, cfg)


if __name__ == "__main__":
    import sys

    from nrnh_torchrl.core.cli import refuse_occupied_run_dir_argv, resume_in_place_argv

    refuse_occupied_run_dir_argv(sys.argv[1:])
    sys.argv[1:] = resume_in_place_argv(sys.argv[1:])
    main()
