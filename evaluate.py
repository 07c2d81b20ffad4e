"""Evaluate a trained agent on a generalisation suite: ``python evaluate.py suite=zero_shot checkpoint=<path>``.

Suites (``conf/suite``): zero_shot (thesis Table 7), warm_up (§3.5.2), stress_sweep (Table 8).
"""

from __future__ import annotations

import hydra
from omegaconf import DictConfig


@hydra.main(version_base="1.3", config_path="conf", config_name="evaluate")
def main(cfg: DictConfig) -> None:
    from nrnh_torchrl.core.cli import run_or_exit
    from nrnh_torchrl.jobs import evaluate

    run_or_exit(evaluate, cfg)


if __name__ == "__main__":
    main()
