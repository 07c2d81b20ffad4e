"""Evaluate a trained agent on a generalisation suite: ``python evaluate.py suite=zero_shot checkpoint=<path>``.

Suites (``conf/suite``): zero_shot (thesis Table 7), warm_up (§3.5.2), stress_sweep (Table 8).
"""

from __future__ import annotations

import sys

import hydra
from omegaconf import DictConfig

from nrnh_torchrl.errors import CheckpointError, ConfigError


@hydra.main(version_base="1.3", config_path="conf", config_name="evaluate")
def main(cfg: DictConfig) -> None:
    from nrnh_torchrl.evaluation.suite_run import evaluate_job

    try:
        evaluate_job(cfg)
    except (ConfigError, CheckpointError) as exc:
        print(f"error: {exc}", file=sys.stderr, flush=True)
        sys.exit(2)


if __name__ == "__main__":
    main()
